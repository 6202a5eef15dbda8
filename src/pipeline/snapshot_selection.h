#pragma once
// Which IQL snapshot a cluster serves (docs/iql.md, "Snapshot selection"). Beyond the seed,
// which serves the policy of the last step. Every `every` steps (and at the last) the trainer
// saves its policy as a candidate; after training, each candidate runs sim episodes whose seeds
// are drawn apart from the validation gate's. Among the candidates that fell no more often than
// the gate allows, the cluster keeps the one its learned reward scores highest per step; when
// none is that safe, the one that fell least. It is model selection on episodes the gate never
// sees: the gate then judges the choice on its own episodes.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/policy.h"
#include "util/config.h"
#include "world/rollouts.h"

namespace prec::pipeline {

struct SnapshotSelectionConfig {
  long every = 0;          // steps between candidate snapshots; 0 = the last step's policy
  int episodes = 0;        // selection episodes per candidate
  std::uint64_t seed = 0;  // episode e resets with deriveSeed(seed, e)
  int max_steps = 0;       // step budget per episode (0 = the env's time limit)
  bool enabled() const { return every > 0; }
};
// The snapshot_selection: section. Throws prec::Error naming the key and the value.
SnapshotSelectionConfig snapshotSelectionConfigFrom(const ConfigSection& section);

// The candidate steps of a run of `steps` steps: every, 2 every, ..., and steps itself.
std::vector<long> candidateSteps(long steps, long every);

// One candidate's outcome on the selection episodes.
struct SnapshotScore {
  long step = 0;
  int ended_early = 0;  // episodes that fell or met a non-finite value
  int episodes = 0;
  double reward_per_step = 0;  // the cluster's learned reward, mean over every step
};
// The cluster's learned per-step reward of (states obs x n, actions act x n).
using StepRewardFn =
    std::function<Eigen::VectorXf(const Eigen::MatrixXf& states, const Eigen::MatrixXf& actions)>;
// The selection episodes of `policy` in `env` (thread-safe: its own env; the policy is not shared).
std::vector<world::RolloutEpisode> selectionEpisodes(const std::string& env, policy::Policy& policy,
                                                     const SnapshotSelectionConfig& config);
// A candidate's score from its selection episodes, its steps scored with `reward`.
SnapshotScore scoreEpisodes(long step, const std::vector<world::RolloutEpisode>& episodes,
                            const StepRewardFn& reward);
// The index of the chosen candidate: among those whose share of early ends is at most
// max_early_rate, the highest reward per step; with none, the fewest early ends. The later
// step wins a tie. Throws prec::Error on an empty list.
std::size_t chooseSnapshot(const std::vector<SnapshotScore>& candidates, double max_early_rate);

}  // namespace prec::pipeline
