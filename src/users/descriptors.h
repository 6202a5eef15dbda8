#pragma once
// The trajectory descriptors phi_e(tau) in [0,1]^3 (docs/users.md has every formula).
// The robot's descriptor family (robots::RobotInfo) picks the three components:
//   gait (hopper, walker2d):        [energy efficiency, postural stability, gait regularity]
//   heading (halfcheetah, ant):     [postural stability, directional consistency, target-speed
//                                    tracking]
// and its named observation ranges say where each per-step quantity sits.
// Each component is a weighted statistic of per-step quantities with step weights u_t
// (uniform by default; the myopic noise passes u_t proportional to lambda^(T-t)), mapped to
// [0,1] by a calibrated logistic squash of its logarithm. The constants live in
// config/descriptors.yaml.
#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "util/config.h"

namespace prec::users {

// One segment as stored in a pool: row-major T x obs_dim states and T x act_dim actions.
struct SegmentView {
  const float* obs = nullptr;
  const float* act = nullptr;
  int length = 0;
  int obs_dim = 0;
  int act_dim = 0;
};

// phi = 1 / (1 + exp(sign * (g - center) / scale)) with g = log(eps + raw statistic);
// sign = +1 because every raw statistic is "lower is better".
struct Squash {
  double center = 0;
  double scale = 1;
};

struct DescriptorConfig {
  std::string env;
  std::array<std::string, 3> names;
  std::array<Squash, 3> squash;
  double eps = 0;           // floor inside the log, keeps g finite for a perfect segment
  double rate_tau = 0;      // s: pitch rate counts as tau * rate in postural stability
  double target_speed = 0;  // m/s: halfcheetah, ant target-speed tracking
};

// The descriptors: section of config/descriptors.yaml: the shared eps and one entry per env.
struct DescriptorsConfig {
  std::map<std::string, DescriptorConfig> envs;
};
// Reads every env present (an unknown env name is an error); throws prec::Error naming the
// key and the file when one is missing or malformed.
DescriptorsConfig descriptorsConfigFrom(const ConfigSection& section);
// The env's constants; throws naming the env when the file has none for it.
const DescriptorConfig& descriptorConfig(const DescriptorsConfig& config, const std::string& env);

// Index of the forward velocity vx in the env's observation (its root_velocity range).
int forwardVelocityIndex(const std::string& env);

std::vector<double> uniformWeights(int length);
// u_t = lambda^(T-t) / sum_t' lambda^(T-t'), t = 1..T: the last step weighs most.
std::vector<double> myopicWeights(int length, double lambda);

// The three raw "lower is better" statistics before the squash (for calibration).
// Throws prec::Error naming the field when dims do not match the env or u has the wrong size.
Eigen::Vector3d rawDescriptors(const DescriptorConfig& p, const SegmentView& seg,
                               const std::vector<double>& u);
// phi_e(tau) in [0,1]^3.
Eigen::Vector3d describe(const DescriptorConfig& p, const SegmentView& seg,
                         const std::vector<double>& u);
Eigen::Vector3d describe(const DescriptorConfig& p, const SegmentView& seg);
Eigen::Vector3d squashRaw(const DescriptorConfig& p, const Eigen::Vector3d& raw);

}  // namespace prec::users
