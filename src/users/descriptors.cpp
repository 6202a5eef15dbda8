#include "users/descriptors.h"

#include <cmath>


#include "robots/robot_info.h"
#include "util/error.h"

namespace prec::users {
namespace {

// Where each per-step quantity sits in the robot's observation, from its named ranges
// (robots/robot_info.h). The first obs_min entries follow the layout; datasets may append more
// (the ant's contact forces).
struct Layout {
  bool planar = true;  // tilt from the pitch angle, else from the base quaternion
  bool gait = true;    // the descriptor family: gait (walkers) or heading (runners)
  int joints = 0;
  int obs_min = 0;
  int vel = 0;        // vx, then the second planar velocity component
  int joint_vel = 0;  // joint rates
  int tilt = 0;       // the pitch, or the quaternion w, x, y, z
  int tilt_rate = 0;  // the pitch rate, or the angular velocity about body x, y
};

Layout layoutFor(const std::string& env) {
  const robots::RobotInfo& r = robots::robotInfo(env);
  Layout l;
  l.planar = !r.free_base;
  l.gait = r.descriptor_family == robots::DescriptorFamily::kGait;
  l.joints = r.range(robots::kJointVelocities).size;
  l.obs_min = r.obs_dim;
  l.vel = r.range(robots::kRootVelocity).start;
  l.joint_vel = r.range(robots::kJointVelocities).start;
  l.tilt = r.range(l.planar ? robots::kTorsoPitch : robots::kTorsoOrientation).start;
  l.tilt_rate = r.range(l.planar ? robots::kPitchRate : robots::kAngularVelocity).start;
  return l;
}

bool isLocomotionWalker(const std::string& env) {
  return layoutFor(env).gait;
}

// Torso tilt from upright (rad) and its rate: planar pitch, or the free base's angle between
// body z and world z from the quaternion with its roll/pitch angular velocity.
void tilt(const Layout& l, const float* o, double* angle, double* rate) {
  if (l.planar) {
    // Wrapped to (-pi, pi]: the cheetah's pitch hinge is unbounded and can turn over fully.
    *angle = std::atan2(std::sin(double(o[l.tilt])), std::cos(double(o[l.tilt])));
    *rate = o[l.tilt_rate];
    return;
  }
  const double w = o[l.tilt], x = o[l.tilt + 1], y = o[l.tilt + 2], z = o[l.tilt + 3];
  *angle = 2.0 * std::atan2(std::sqrt(x * x + y * y), std::sqrt(w * w + z * z));
  *rate = std::hypot(static_cast<double>(o[l.tilt_rate]), static_cast<double>(o[l.tilt_rate + 1]));
}

// Postural stability raw: sqrt(sum_t u_t (theta_t^2 + (tau * omega_t)^2)), rad.
double postureRaw(const DescriptorConfig& p, const Layout& l, const SegmentView& s,
                  const std::vector<double>& u) {
  double acc = 0;
  for (int t = 0; t < s.length; ++t) {
    double a, r;
    tilt(l, s.obs + t * s.obs_dim, &a, &r);
    acc += u[t] * (a * a + p.rate_tau * p.rate_tau * r * r);
  }
  return std::sqrt(acc);
}

// Energy raw: sum_t u_t mean_j |a_tj * qdot_tj|, normalised actuator power (actions in [-1,1]).
double energyRaw(const Layout& l, const SegmentView& s, const std::vector<double>& u) {
  double acc = 0;
  for (int t = 0; t < s.length; ++t) {
    const float* o = s.obs + t * s.obs_dim;
    const float* a = s.act + t * s.act_dim;
    double power = 0;
    for (int j = 0; j < l.joints; ++j) power += std::abs(double(a[j]) * o[l.joint_vel + j]);
    acc += u[t] * power / l.joints;
  }
  return acc;
}

// Gait regularity raw: share of joint-rate variance that changes from one step to the next,
//   sum_t u_t |qd_t - qd_{t-1}|^2 / (2 sum_t u_t |qd_t - mean_u qd|^2).
// About 1 for white jitter, near 0 for a smooth rhythmic gait; scale-free, so it does not
// measure how much the joints move (that is energy's job).
double gaitRaw(const Layout& l, const SegmentView& s, const std::vector<double>& u) {
  const int J = l.joints;
  std::vector<double> mean(J, 0.0);
  for (int t = 0; t < s.length; ++t)
    for (int j = 0; j < J; ++j) mean[j] += u[t] * s.obs[t * s.obs_dim + l.joint_vel + j];
  double var = 0, diff = 0, diff_w = 0;
  for (int t = 0; t < s.length; ++t) {
    const float* o = s.obs + t * s.obs_dim + l.joint_vel;
    for (int j = 0; j < J; ++j) var += u[t] * (o[j] - mean[j]) * (o[j] - mean[j]);
    if (t == 0) continue;
    const float* prev = o - s.obs_dim;
    double d = 0;
    for (int j = 0; j < J; ++j) d += (double(o[j]) - prev[j]) * (double(o[j]) - prev[j]);
    diff += u[t] * d;
    diff_w += u[t];
  }
  if (diff_w <= 0) return 0;
  return (diff / diff_w) / (2.0 * var + 1e-12);
}

// Planar velocity used for direction: (vx, vz) for halfcheetah, (vx, vy) for ant.
void planarVelocity(const Layout& l, const float* o, double* vx, double* vy) {
  *vx = o[l.vel];
  *vy = o[l.vel + 1];
}

// Directional consistency raw: 1 - |sum_t u_t v_t| / sum_t u_t |v_t| (1 - resultant length):
// 0 when the body moves along one direction throughout, near 1 when it wanders.
double directionRaw(const Layout& l, const SegmentView& s, const std::vector<double>& u) {
  double sx = 0, sy = 0, norm = 0;
  for (int t = 0; t < s.length; ++t) {
    double vx, vy;
    planarVelocity(l, s.obs + t * s.obs_dim, &vx, &vy);
    sx += u[t] * vx;
    sy += u[t] * vy;
    norm += u[t] * std::hypot(vx, vy);
  }
  if (norm <= 0) return 1;
  return 1.0 - std::hypot(sx, sy) / norm;
}

// Target-speed tracking raw: sqrt(sum_t u_t (vx_t - v*)^2), m/s.
double speedRaw(const DescriptorConfig& p, const Layout& l, const SegmentView& s,
                const std::vector<double>& u) {
  double acc = 0;
  for (int t = 0; t < s.length; ++t) {
    const double e = s.obs[t * s.obs_dim + l.vel] - p.target_speed;
    acc += u[t] * e * e;
  }
  return std::sqrt(acc);
}

Squash readSquash(const ConfigSection& section) {
  Squash s{section.get<double>("center"), section.get<double>("scale")};
  if (!(s.scale > 0)) section.fail("scale", "must be > 0");
  return s;
}

DescriptorConfig envConfigFrom(const ConfigSection& e, const std::string& env, double eps) {
  layoutFor(env);  // rejects an unknown env by name
  DescriptorConfig p;
  p.env = env;
  p.eps = eps;
  p.rate_tau = e.get<double>("rate_tau");
  const bool walker = isLocomotionWalker(env);
  if (!walker) p.target_speed = e.get<double>("target_speed");
  const std::array<std::string, 3> keys =
      walker ? std::array<std::string, 3>{"energy", "posture", "gait"}
             : std::array<std::string, 3>{"posture", "direction", "speed"};
  const std::array<std::string, 3> names =
      walker
          ? std::array<std::string, 3>{"energy_efficiency", "postural_stability", "gait_regularity"}
          : std::array<std::string, 3>{"postural_stability", "directional_consistency",
                                       "target_speed_tracking"};
  for (int k = 0; k < 3; ++k) {
    p.names[k] = names[k];
    p.squash[k] = readSquash(e.sub(keys[k]));
  }
  return p;
}

}  // namespace

DescriptorsConfig descriptorsConfigFrom(const ConfigSection& section) {
  DescriptorsConfig c;
  const double eps = section.get<double>("eps");
  if (!(eps >= 0)) section.fail("eps", "must be >= 0");
  for (const std::string& env : section.keys())
    if (env != "eps") c.envs[env] = envConfigFrom(section.sub(env), env, eps);
  section.rejectUnknown();
  return c;
}

const DescriptorConfig& descriptorConfig(const DescriptorsConfig& config, const std::string& env) {
  layoutFor(env);  // rejects an unknown env by name
  const auto it = config.envs.find(env);
  if (it == config.envs.end())
    throw Error(msg("descriptors: no constants for env '", env, "' (descriptors.", env, ")"));
  return it->second;
}

int forwardVelocityIndex(const std::string& env) {
  return layoutFor(env).vel;
}

std::vector<double> uniformWeights(int length) {
  return std::vector<double>(length > 0 ? length : 0, length > 0 ? 1.0 / length : 0.0);
}

std::vector<double> myopicWeights(int length, double lambda) {
  if (!(lambda > 0 && lambda <= 1)) throw Error(msg("myopic lambda ", lambda, " is not in (0, 1]"));
  std::vector<double> u(length > 0 ? length : 0);
  double sum = 0, w = 1;
  for (int t = length - 1; t >= 0; --t, w *= lambda) {  // u_T = 1, u_{T-1} = lambda, ...
    u[t] = w;
    sum += w;
  }
  for (double& x : u) x /= sum;
  return u;
}

Eigen::Vector3d rawDescriptors(const DescriptorConfig& p, const SegmentView& seg,
                               const std::vector<double>& u) {
  const Layout l = layoutFor(p.env);
  if (seg.length < 2) throw Error(msg("segment length ", seg.length, " must be at least 2"));
  if (seg.obs_dim < l.obs_min)
    throw Error(msg("segment obs_dim ", seg.obs_dim, " is smaller than ", p.env, "'s ", l.obs_min));
  if (seg.act_dim != l.joints)
    throw Error(msg("segment act_dim ", seg.act_dim, " is not ", p.env, "'s ", l.joints));
  if (static_cast<int>(u.size()) != seg.length)
    throw Error(msg("step weights: size ", u.size(), " is not the segment length ", seg.length));
  if (l.gait) return {energyRaw(l, seg, u), postureRaw(p, l, seg, u), gaitRaw(l, seg, u)};
  return {postureRaw(p, l, seg, u), directionRaw(l, seg, u), speedRaw(p, l, seg, u)};
}

Eigen::Vector3d squashRaw(const DescriptorConfig& p, const Eigen::Vector3d& raw) {
  Eigen::Vector3d phi;
  for (int k = 0; k < 3; ++k) {
    const double g = std::log(p.eps + raw[k]);
    phi[k] = 1.0 / (1.0 + std::exp((g - p.squash[k].center) / p.squash[k].scale));
  }
  return phi;
}

Eigen::Vector3d describe(const DescriptorConfig& p, const SegmentView& seg,
                         const std::vector<double>& u) {
  return squashRaw(p, rawDescriptors(p, seg, u));
}

Eigen::Vector3d describe(const DescriptorConfig& p, const SegmentView& seg) {
  return describe(p, seg, uniformWeights(seg.length));
}

}  // namespace prec::users
