#pragma once
// What each user gets from the policy that serves them, and the social welfare of that
// utility profile (docs/welfare.md). Ground truth (the users' true weights W) is read here, in
// eval, never in learning or deploy. Nothing here is PREC-specific: one policy per cluster,
// one per user or a single pooled policy all go through the same user -> policy map.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "users/descriptors.h"
#include "util/config.h"
#include "world/rollouts.h"

namespace prec::eval {

// The eval: section of config/paper.yaml.
struct EvalConfig {
  int rollout_episodes = 0;         // episodes per policy for E[phi]
  int segment_length = 0;           // steps per evaluation segment
  double egalitarian_fraction = 0;  // share of worst-off users in the egalitarian welfare
  std::vector<int> ks;              // cluster counts of the experiments
};
// Throws prec::Error naming the key for a missing key, rollout_episodes < 1,
// segment_length < 1, a fraction outside (0, 1] or a k < 1.
EvalConfig evalConfigFrom(const ConfigSection& section);

// E[phi] of one policy over its rollouts. Each episode is cut into non-overlapping
// segment_length windows from its first step and each full window is described by phi.
// Every episode counts floor(max_steps / segment_length) segment slots. An episode that ended
// early (the robot fell, or a non-finite number stopped it) scores phi = 0 on every slot it did
// not fill, including the partial window in which it ended; so a policy that falls at once gets
// E[phi] = 0 and one that falls half-way loses half its slots. A tail shorter than
// segment_length of an episode that ran its whole budget is dropped (none at 1000 / 50).
struct ExpectedDescriptors {
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();
  int slots = 0;      // segment slots averaged over
  int described = 0;  // slots filled by a described full window (the rest scored 0)
};
// Throws prec::Error naming the field for segment_length < 1, an episode whose budget is
// shorter than one segment, no rollouts, or state/action dims that do not fit the descriptors.
ExpectedDescriptors expectedDescriptors(const std::vector<world::RolloutEpisode>& rollouts,
                                        int segment_length, const users::DescriptorConfig& params);

// E[phi] of a controller: config.rollout_episodes seeded episodes (world::rolloutEpisodes, up
// to the env's step limit) cut into config.segment_length segments as above.
ExpectedDescriptors policyDescriptors(const std::string& env, const world::ActionFn& action_fn,
                                      const EvalConfig& config,
                                      const users::DescriptorConfig& params, std::uint64_t seed);

// u_i = w_i . E[phi of the policy serving i]. `policy_phi` has one E[phi] per policy,
// `policy_of_user[i]` indexes it, `w` is N x 3. Throws prec::Error naming the user for a
// policy index out of range, or when the sizes disagree.
Eigen::VectorXd userUtilities(const std::vector<Eigen::Vector3d>& policy_phi,
                              const std::vector<int>& policy_of_user, const Eigen::MatrixXd& w);

// How many users form the worst-off share: ceil(fraction * N) (a product that is a whole
// number up to rounding error is not rounded up), at least 1. 30 users at 0.3 -> 9; 10 -> 3;
// 5 -> 2.
int worstOffCount(int users, double fraction);

struct Welfare {
  double utilitarian = 0;  // mean u_i
  double egalitarian = 0;  // mean of the worstOffCount lowest u_i
  double nash = 0;         // geometric mean of u_i; 0 as soon as one user gets u_i = 0
  int worst_off = 0;       // users in the egalitarian mean
};
// Throws prec::Error naming the user for a negative or non-finite utility (phi in [0,1]^3 and
// w on the simplex give u_i in [0, 1]), or for an empty profile.
Welfare welfare(const Eigen::VectorXd& utilities, double egalitarian_fraction);

}  // namespace prec::eval
