// Seeded rollouts: shapes, determinism, per-episode seeds, non-finite numbers recorded (never
// thrown), early termination and the env's action bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nn/rng.h"
#include "util/error.h"
#include "world/rollouts.h"

namespace prec::world {
namespace {

const ActionFn kZero = [](const float*, float* a) { a[0] = a[1] = a[2] = 0.0f; };

TEST(Rollouts, ShapesSeedsAndDeterminism) {
  const auto a = rolloutEpisodes("hopper", kZero, 3, 7, 20);
  const auto b = rolloutEpisodes("hopper", kZero, 3, 7, 20);
  ASSERT_EQ(a.size(), 3u);
  for (int e = 0; e < 3; ++e) {
    EXPECT_EQ(a[e].seed, nn::deriveSeed(7, e));
    EXPECT_EQ(a[e].max_steps, 20);
    EXPECT_EQ(a[e].length(), 20);  // standing still does not fall within 20 steps
    EXPECT_EQ(a[e].states.rows(), 11);
    EXPECT_EQ(a[e].actions.rows(), 3);
    EXPECT_EQ(a[e].actions.cols(), 20);
    EXPECT_EQ(a[e].rewards.size(), 20u);
    EXPECT_FALSE(a[e].terminated);
    EXPECT_FALSE(a[e].non_finite);
    EXPECT_EQ(a[e].states, b[e].states);
    EXPECT_EQ(a[e].rewards, b[e].rewards);
  }
  // Each episode resets with its own noise.
  EXPECT_NE(a[0].states.col(0), a[1].states.col(0));
}

TEST(Rollouts, StatesAreTheObservationsTheControllerSaw) {
  std::vector<Eigen::VectorXf> seen;
  const ActionFn record = [&](const float* obs, float* a) {
    seen.emplace_back(Eigen::Map<const Eigen::VectorXf>(obs, 11));
    a[0] = 0.5f;
    a[1] = -0.5f;
    a[2] = 0.25f;
  };
  const auto eps = rolloutEpisodes("hopper", record, 1, 3, 5);
  ASSERT_EQ(seen.size(), 5u);
  for (int t = 0; t < 5; ++t) {
    EXPECT_EQ(eps[0].states.col(t), seen[t]);
    EXPECT_FLOAT_EQ(eps[0].actions(1, t), -0.5f);
  }
}

TEST(Rollouts, NonFiniteActionEndsTheEpisodeAndIsRecorded) {
  int calls = 0;
  const ActionFn nan_at_5 = [&](const float*, float* a) {
    a[0] = a[1] = a[2] = 0.0f;
    if (calls++ % 100 == 5) a[1] = std::numeric_limits<float>::quiet_NaN();
  };
  std::vector<RolloutEpisode> eps;
  ASSERT_NO_THROW(eps = rolloutEpisodes("hopper", nan_at_5, 1, 0, 50));
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_TRUE(eps[0].non_finite);
  EXPECT_FALSE(eps[0].terminated);
  EXPECT_EQ(eps[0].length(), 5);
  EXPECT_EQ(eps[0].rewards.size(), 5u);
  EXPECT_NE(eps[0].non_finite_detail.find("step 5: action[1]"), std::string::npos)
      << eps[0].non_finite_detail;
  EXPECT_TRUE(eps[0].states.allFinite());
}

TEST(Rollouts, FallingEndsTheEpisodeTerminated) {
  // Full torque on every joint throws the hopper over well before 1000 steps.
  const ActionFn flail = [](const float*, float* a) { a[0] = a[1] = a[2] = 1.0f; };
  const auto eps = rolloutEpisodes("hopper", flail, 2, 1, 0);
  for (const RolloutEpisode& ep : eps) {
    EXPECT_EQ(ep.max_steps, 1000);
    EXPECT_TRUE(ep.terminated);
    EXPECT_LT(ep.length(), 1000);
    EXPECT_GT(ep.length(), 0);
    EXPECT_TRUE(ep.endedEarly());
  }
}

TEST(Rollouts, BadArgumentsNameTheField) {
  EXPECT_THROW(rolloutEpisodes("hopper", kZero, -1, 0), Error);
  EXPECT_THROW(rolloutEpisodes("hopper", kZero, 1, 0, -5), Error);
  EXPECT_THROW(rolloutEpisodes("humanoid", kZero, 1, 0), Error);
  try {
    rolloutEpisodes("hopper", kZero, -1, 0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episodes -1"), std::string::npos) << e.what();
  }
}

TEST(Rollouts, ActionBoundsAreTheCtrlRange) {
  const ActionBounds b = actionBounds("walker2d");
  ASSERT_EQ(b.low.size(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(b.low[i], -1.0);
    EXPECT_EQ(b.high[i], 1.0);
  }
}

}  // namespace
}  // namespace prec::world
