#include "eval/welfare.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace prec::eval {

EvalConfig evalConfigFrom(const ConfigSection& section) {
  EvalConfig c;
  c.rollout_episodes = section.get<int>("rollout_episodes");
  c.segment_length = section.get<int>("segment_length");
  c.egalitarian_fraction = section.get<double>("egalitarian_fraction");
  c.ks = section.get<std::vector<int>>("ks");
  section.rejectUnknown();
  if (c.rollout_episodes < 1) section.fail("rollout_episodes", "must be >= 1");
  if (c.segment_length < 1) section.fail("segment_length", "must be >= 1");
  if (!(c.egalitarian_fraction > 0 && c.egalitarian_fraction <= 1))
    section.fail("egalitarian_fraction", "must be in (0, 1]");
  for (int k : c.ks)
    if (k < 1) section.fail("ks", msg("holds ", k, ", every k must be >= 1"));
  return c;
}

ExpectedDescriptors expectedDescriptors(const std::vector<world::RolloutEpisode>& rollouts,
                                        int segment_length, const users::DescriptorConfig& params) {
  if (segment_length < 1)
    throw Error(msg("expected descriptors: segment_length ", segment_length, " must be >= 1"));
  if (rollouts.empty()) throw Error("expected descriptors: rollouts: none given");
  ExpectedDescriptors out;
  for (std::size_t e = 0; e < rollouts.size(); ++e) {
    const world::RolloutEpisode& ep = rollouts[e];
    const int slots = ep.max_steps / segment_length;
    if (slots < 1)
      throw Error(msg("expected descriptors: episode ", e, ": max_steps ", ep.max_steps,
                      " is shorter than segment_length ", segment_length));
    const int full = std::min(slots, ep.length() / segment_length);
    for (int j = 0; j < full; ++j) {
      users::SegmentView seg;
      seg.obs = ep.states.data() + static_cast<Eigen::Index>(j) * segment_length * ep.states.rows();
      seg.act =
          ep.actions.data() + static_cast<Eigen::Index>(j) * segment_length * ep.actions.rows();
      seg.length = segment_length;
      seg.obs_dim = static_cast<int>(ep.states.rows());
      seg.act_dim = static_cast<int>(ep.actions.rows());
      out.phi += users::describe(params, seg);
    }
    out.described += full;
    // An episode that ended early scores 0 on the slots it left unfilled; one that ran its
    // budget has no unfilled slot (only a dropped tail shorter than a segment).
    out.slots += ep.endedEarly() ? slots : full;
  }
  if (out.slots > 0) out.phi /= out.slots;
  return out;
}

ExpectedDescriptors policyDescriptors(const std::string& env, const world::ActionFn& action_fn,
                                      const EvalConfig& config,
                                      const users::DescriptorConfig& params, std::uint64_t seed) {
  return expectedDescriptors(world::rolloutEpisodes(env, action_fn, config.rollout_episodes, seed),
                             config.segment_length, params);
}

Eigen::VectorXd userUtilities(const std::vector<Eigen::Vector3d>& policy_phi,
                              const std::vector<int>& policy_of_user, const Eigen::MatrixXd& w) {
  if (w.cols() != 3) throw Error(msg("utilities: w has ", w.cols(), " columns, expected 3"));
  if (static_cast<std::size_t>(w.rows()) != policy_of_user.size())
    throw Error(msg("utilities: w has ", w.rows(), " users but policy_of_user has ",
                    policy_of_user.size()));
  Eigen::VectorXd u(w.rows());
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    const int p = policy_of_user[i];
    if (p < 0 || p >= static_cast<int>(policy_phi.size()))
      throw Error(
          msg("utilities: user ", i, ": policy ", p, " is not in [0, ", policy_phi.size(), ")"));
    u[i] = w.row(i).dot(policy_phi[p]);
  }
  return u;
}

int worstOffCount(int users, double fraction) {
  if (users < 1) throw Error(msg("welfare: users ", users, " must be >= 1"));
  if (!(fraction > 0 && fraction <= 1))
    throw Error(msg("welfare: egalitarian_fraction ", fraction, " is not in (0, 1]"));
  const double exact = fraction * users;
  const int count = static_cast<int>(std::ceil(exact - 1e-9 * users));
  return std::clamp(count, 1, users);
}

Welfare welfare(const Eigen::VectorXd& utilities, double egalitarian_fraction) {
  const int n = static_cast<int>(utilities.size());
  if (n == 0) throw Error("welfare: utilities: no user");
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(utilities[i]) || utilities[i] < 0)
      throw Error(
          msg("welfare: user ", i, ": utility ", utilities[i], " is not a finite number >= 0"));
  Welfare out;
  out.worst_off = worstOffCount(n, egalitarian_fraction);
  std::vector<double> sorted(utilities.data(), utilities.data() + n);
  std::sort(sorted.begin(), sorted.end());
  double sum = 0, worst = 0, log_sum = 0;
  bool any_zero = false;
  for (int i = 0; i < n; ++i) {
    sum += sorted[i];
    if (i < out.worst_off) worst += sorted[i];
    if (sorted[i] == 0)
      any_zero = true;
    else
      log_sum += std::log(sorted[i]);
  }
  out.utilitarian = sum / n;
  out.egalitarian = worst / out.worst_off;
  out.nash = any_zero ? 0.0 : std::exp(log_sum / n);
  return out;
}

}  // namespace prec::eval
