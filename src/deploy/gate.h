#pragma once
// The validation gate (docs/deploy.md, "Validation gate"): a cluster's policy is deployable only
// when it passes every check below. The gate sees policies, rewards and held-out scores through
// small callbacks and structs, so it depends on neither the IQL code nor ground truth (it never
// includes users/ or eval/), and tests drive it with fake policies.
//   actions_finite     every action the policy gives on the pool's states is finite
//   actions_in_bounds  ... and inside the env's control range ([-1, 1] for our robots)
//   rollouts_finite    seeded sim rollouts meet no NaN or infinity
//   termination_rate   the share of rollouts that end in a fall is at most max_termination_rate
//   reward_margin      the cluster's learned reward per step on its own rollouts exceeds its
//                      mean over the pool's transitions by at least reward_margin
//   heldout_accuracy   the cluster head predicts its own users' held-out labels at least
//                      min_heldout_accuracy of the time
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data/pool.h"
#include "deploy/manifest.h"
#include "learning/heldout.h"
#include "util/config.h"
#include "world/rollouts.h"

namespace prec::deploy {

// The gate: section of config/paper.yaml.
struct GateConfig {
  int rollout_episodes = 0;
  int rollout_max_steps = 0;
  std::uint64_t rollout_seed = 0;
  double max_termination_rate = 0;
  double min_heldout_accuracy = 0;
  double heldout_share = 0;
  double reward_margin = 0;
};
// Throws prec::Error naming the key for a missing key or a value out of range.
GateConfig gateConfigFrom(const ConfigSection& section);

// Check names, as they appear in manifests and reports.
inline constexpr const char* kCheckActionsFinite = "actions_finite";
inline constexpr const char* kCheckActionsInBounds = "actions_in_bounds";
inline constexpr const char* kCheckRolloutsFinite = "rollouts_finite";
inline constexpr const char* kCheckTerminationRate = "termination_rate";
inline constexpr const char* kCheckRewardMargin = "reward_margin";
inline constexpr const char* kCheckHeldOutAccuracy = "heldout_accuracy";

// Actions for a batch of states: states obs_dim x n in, actions act_dim x n out (sized by the
// gate), e.g. policy::Policy::actBatch.
using PolicyBatchFn = std::function<void(const Eigen::MatrixXf& states, Eigen::MatrixXf& actions)>;
// The cluster's learned per-step reward of (states, actions), obs_dim x n and act_dim x n in,
// n rewards out (e.g. the reward heads' mean logit on the SPR features of each pair).
using ClusterRewardFn =
    std::function<Eigen::VectorXf(const Eigen::MatrixXf& states, const Eigen::MatrixXf& actions)>;

// The pool's transitions the checks run on (a sample of them, or all).
struct PoolTransitions {
  Eigen::MatrixXf states;   // obs_dim x n
  Eigen::MatrixXf actions;  // act_dim x n
  // Optional (empty, or one entry per transition): each transition's episode tier, and
  // whether it lies inside one of the pool's labelling segments. With them the reward_margin
  // detail breaks the pool mean down by tier and by labelled or never-labelled transitions, so
  // a reader sees which behaviours lift the mean the policy must beat.
  std::vector<data::Tier> tier;
  std::vector<std::uint8_t> in_segment;
};

// Every transition of a pool (its row-major N x dim arrays are dim x N column-major), with
// its tier and segment membership. Throws prec::Error naming the field when the arrays do not
// match the pool's dims.
PoolTransitions poolTransitions(const data::Pool& pool);

struct GateCluster {
  int index = 0;
  std::vector<std::string> users;  // the user ids it serves; none = the cluster ended EM empty
  PolicyBatchFn policy_batch;
  world::ActionFn policy_act;  // the same policy, one observation at a time, for rollouts
  ClusterRewardFn reward;
  learning::HeldOutAccuracy heldout;  // its head on its own users' held-out labels
};

struct ClusterGateResult {
  int index = 0;
  std::vector<std::string> users;
  bool empty = false;  // ended EM with no users (reported; the deployer drops or keeps it)
  // Every check in the order of the list above; passed = all of them passed. An empty cluster
  // given without a policy has no checks and is not passed.
  ClusterValidation validation;
  const ValidationCheck* firstFailed() const;
};

struct GateResult {
  std::string env;
  std::vector<ClusterGateResult> clusters;
  bool passed = false;  // every cluster that serves users passed (empty ones do not count)
  std::vector<int> emptyClusters() const;
  // How differently the policies act, over the pool's states (not a check; the report shows it):
  // mean |a_i - a_j| per action entry between the policies of clusters[i] and clusters[j], and
  // of each against the pool's own actions. NaN where a cluster has no policy. K policies that
  // act alike are one policy validated K times.
  Eigen::MatrixXd action_distance;       // K x K, symmetric, 0 on the diagonal
  Eigen::VectorXd pool_action_distance;  // K
};

// Mean |a - b| over every entry of two same-shaped action matrices (act_dim x n).
double meanAbsActionDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b);

// Runs every check for every cluster. The rollouts of all clusters use the same episode seeds.
// Throws prec::Error naming the cluster for a non-empty cluster without policy or reward
// callbacks, or a callback whose output has the wrong size.
GateResult runGate(const GateConfig& config, const std::string& env, const PoolTransitions& pool,
                   const std::vector<GateCluster>& clusters);

// The individual checks, as runGate uses them.
ValidationCheck checkActionsFinite(const Eigen::MatrixXf& actions);
ValidationCheck checkActionsInBounds(const Eigen::MatrixXf& actions,
                                     const world::ActionBounds& bounds);
ValidationCheck checkRolloutsFinite(const std::vector<world::RolloutEpisode>& rollouts);
ValidationCheck checkTerminationRate(const std::vector<world::RolloutEpisode>& rollouts,
                                     double max_rate);
// pool_breakdown: appended to the detail (poolRewardBreakdown's text, or empty).
ValidationCheck checkRewardMargin(double own_per_step, long own_steps, double pool_per_step,
                                  double margin, const std::string& pool_breakdown = "");
// "pool by tier: random 0.02 (20000 steps), ...; inside labelling segments ..., outside ..."
// for per-transition rewards of `pool`; parts whose per-transition vector is empty are left
// out. Throws prec::Error when a non-empty vector's size differs from rewards.size().
std::string poolRewardBreakdown(const Eigen::VectorXf& rewards, const PoolTransitions& pool);
ValidationCheck checkHeldOutAccuracy(const learning::HeldOutAccuracy& heldout, double min_accuracy);

// One welfare row for the report, computed by the caller (the gate never reads ground truth).
struct WelfareRow {
  std::string method;  // e.g. "PREC(3)"
  double utilitarian = 0, egalitarian = 0, nash = 0;
};

// The Markdown report: the verdict, the thresholds, per cluster its users and every check with
// threshold, value and verdict, then the welfare table when rows are given.
std::string validationReport(const GateConfig& config, const GateResult& result,
                             const std::vector<WelfareRow>& welfare = {});
// Writes validationReport to `path`; throws prec::Error naming the path when it cannot.
void writeValidationReport(const std::string& path, const GateConfig& config,
                           const GateResult& result, const std::vector<WelfareRow>& welfare = {});

}  // namespace prec::deploy
