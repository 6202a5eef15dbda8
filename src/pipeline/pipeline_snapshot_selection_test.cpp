// Snapshot selection: a policy's early ends are counted on the selection episodes (a zero-torque
// Hopper falls in every one, and nothing falls within three steps) and its steps are scored by
// the reward function; the choice is the best-rewarded safe candidate, else the one that fell
// least, the later step on a tie.
#include <gtest/gtest.h>

#include "nn/mlp.h"
#include "pipeline/snapshot_selection.h"
#include "policy/policy.h"

namespace prec::pipeline {
namespace {

// A Hopper policy whose every action is 0 (no torque: the body folds and falls).
policy::Policy zeroHopperPolicy() {
  nn::MlpConfig shape;
  shape.sizes = {11, 8, 6};
  nn::Mlp actor(shape, 7);
  for (int l = 0; l < actor.numLayers(); ++l) {
    actor.weight(l).setZero();
    actor.bias(l).setZero();
  }
  return policy::Policy(actor, nn::Vector::Zero(11), nn::Vector::Ones(11));
}

SnapshotSelectionConfig selection(int episodes, int max_steps) {
  SnapshotSelectionConfig c;
  c.every = 100;
  c.episodes = episodes;
  c.seed = 1000;
  c.max_steps = max_steps;
  return c;
}

TEST(SnapshotSelection, CountsTheEpisodesThatEndEarly) {
  policy::Policy zero = zeroHopperPolicy();
  // Reward: the first observation entry (the torso height) of each step.
  const StepRewardFn height = [](const Eigen::MatrixXf& states, const Eigen::MatrixXf&) {
    return Eigen::VectorXf(states.row(0).transpose());
  };
  const SnapshotScore falls =
      scoreEpisodes(300, selectionEpisodes("hopper", zero, selection(4, 1000)), height);
  EXPECT_EQ(falls.step, 300);
  EXPECT_EQ(falls.episodes, 4);
  EXPECT_EQ(falls.ended_early, 4);
  const SnapshotScore short_budget =
      scoreEpisodes(300, selectionEpisodes("hopper", zero, selection(4, 3)), height);
  EXPECT_EQ(short_budget.ended_early, 0);
  // The Hopper resets at height 1.25 (+-0.005) and starts to sink.
  EXPECT_NEAR(short_budget.reward_per_step, 1.25, 0.02);
}

TEST(SnapshotSelection, ChoosesTheBestRewardedSafeCandidateElseTheOneThatFellLeast) {
  // {step, ended_early, episodes, reward_per_step}; at most 2 of 10 may fall.
  const std::vector<SnapshotScore> mixed{
      {100, 0, 10, 0.1}, {200, 2, 10, 0.5}, {300, 3, 10, 9.0}, {400, 1, 10, 0.4}};
  EXPECT_EQ(chooseSnapshot(mixed, 0.2), 1u);  // step 300 rewards most but falls too often
  const std::vector<SnapshotScore> unsafe{{100, 6, 10, 1.0}, {200, 4, 10, 0.0}, {300, 5, 10, 2.0}};
  EXPECT_EQ(chooseSnapshot(unsafe, 0.2), 1u);  // none is safe: the fewest falls
  const std::vector<SnapshotScore> tie{{100, 0, 10, 0.5}, {200, 1, 10, 0.5}, {300, 9, 10, 0.5}};
  EXPECT_EQ(chooseSnapshot(tie, 0.2), 1u);  // equal reward among the safe: the later step
  EXPECT_EQ(chooseSnapshot({{700, 9, 10, 0.0}}, 0.2), 0u);
  EXPECT_THROW(chooseSnapshot({}, 0.2), Error);
  EXPECT_EQ(candidateSteps(1000, 300), (std::vector<long>{300, 600, 900, 1000}));
  EXPECT_EQ(candidateSteps(600, 300), (std::vector<long>{300, 600}));
  EXPECT_EQ(candidateSteps(50, 0), (std::vector<long>{50}));
}

TEST(SnapshotSelection, ConfigRefusesBadValuesNamingTheKey) {
  auto load = [](const std::string& yaml) {
    return snapshotSelectionConfigFrom(Config::parse(yaml, "test").section("snapshot_selection"));
  };
  EXPECT_EQ(load("snapshot_selection: {every: 0, episodes: 3, seed: 1, max_steps: 0}").enabled(),
            false);
  try {
    load("snapshot_selection: {every: 10, episodes: 0, seed: 1, max_steps: 0}");
    FAIL() << "episodes 0 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episodes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      load("snapshot_selection: {every: 10, episodes: 2, seed: 1, max_steps: 0, extra: 1}"), Error);
}

}  // namespace
}  // namespace prec::pipeline
