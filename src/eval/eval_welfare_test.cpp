// Welfare against hand-computed values: E[phi] with the segment-slot rule (falls score 0),
// u_i = w_i . E[phi], the worst-off count, utilitarian / egalitarian / Nash, the eval loader.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/welfare.h"
#include "util/error.h"

namespace prec::eval {
namespace {

constexpr int kObs = 11, kAct = 3;  // hopper

// Hopper descriptors whose squash centres sit at g = log(eps): an all-zero segment (no
// power, no tilt, no joint motion) scores exactly 0.5 on each component.
users::DescriptorConfig zeroCentred() {
  users::DescriptorConfig p;
  p.env = "hopper";
  p.names = {"energy", "posture", "gait"};
  p.eps = 1e-3;
  p.rate_tau = 0.1;
  for (auto& s : p.squash) s = {std::log(p.eps), 1.0};
  return p;
}

// A still episode of `length` steps with budget `max_steps`.
world::RolloutEpisode still(int length, int max_steps, bool terminated) {
  world::RolloutEpisode ep;
  ep.max_steps = max_steps;
  ep.states = Eigen::MatrixXf::Zero(kObs, length);
  ep.actions = Eigen::MatrixXf::Zero(kAct, length);
  ep.rewards.assign(length, 1.0);
  ep.terminated = terminated;
  return ep;
}

TEST(ExpectedDescriptors, FullEpisodesAverageTheirSegments) {
  const ExpectedDescriptors e = expectedDescriptors({still(100, 100, false)}, 50, zeroCentred());
  EXPECT_EQ(e.slots, 2);
  EXPECT_EQ(e.described, 2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.phi[c], 0.5, 1e-12);
}

TEST(ExpectedDescriptors, SegmentsAreCutFromTheFirstStep) {
  // Steps 50..99 hold a constant pitch of 0.1 rad: with the posture centre at log(eps + 0.1)
  // that window scores 0.5 on posture and the still window 1 / (1 + eps / (eps + 0.1)).
  users::DescriptorConfig p = zeroCentred();
  p.squash[1].center = std::log(p.eps + 0.1);
  world::RolloutEpisode ep = still(100, 100, false);
  ep.states.block(1, 50, 1, 50).setConstant(0.1f);
  const ExpectedDescriptors e = expectedDescriptors({ep}, 50, p);
  const double still_posture = 1.0 / (1.0 + p.eps / (p.eps + 0.1));  // 0.990196...
  EXPECT_NEAR(e.phi[1], (still_posture + 0.5) / 2, 1e-6);
  EXPECT_NEAR(e.phi[0], 0.5, 1e-12);
}

TEST(ExpectedDescriptors, AFallScoresZeroOnTheSlotsLeft) {
  // A fall at step 60 of 100: one described window (0.5) and one lost slot (0).
  // Beside a full episode: (0.5 + 0.5 + 0.5 + 0) / 4.
  const ExpectedDescriptors e =
      expectedDescriptors({still(100, 100, false), still(60, 100, true)}, 50, zeroCentred());
  EXPECT_EQ(e.slots, 4);
  EXPECT_EQ(e.described, 3);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.phi[c], 0.375, 1e-12);
}

TEST(ExpectedDescriptors, APolicyThatFallsAtOnceGetsZero) {
  const ExpectedDescriptors e =
      expectedDescriptors({still(10, 1000, true), still(3, 1000, true)}, 50, zeroCentred());
  EXPECT_EQ(e.slots, 40);
  EXPECT_EQ(e.described, 0);
  EXPECT_EQ(e.phi, Eigen::Vector3d::Zero());
}

TEST(ExpectedDescriptors, ANonFiniteEndIsScoredLikeAFall) {
  world::RolloutEpisode ep = still(50, 150, false);
  ep.non_finite = true;
  const ExpectedDescriptors e = expectedDescriptors({ep}, 50, zeroCentred());
  EXPECT_EQ(e.slots, 3);
  EXPECT_NEAR(e.phi[2], 0.5 / 3, 1e-12);
}

TEST(ExpectedDescriptors, TheTailOfAFullBudgetIsDropped) {
  // Budget 120: two windows, the 20-step tail is not a segment and costs nothing.
  const ExpectedDescriptors e = expectedDescriptors({still(120, 120, false)}, 50, zeroCentred());
  EXPECT_EQ(e.slots, 2);
  EXPECT_NEAR(e.phi[0], 0.5, 1e-12);
}

TEST(ExpectedDescriptors, BadInputNamesTheField) {
  EXPECT_THROW(expectedDescriptors({}, 50, zeroCentred()), Error);
  EXPECT_THROW(expectedDescriptors({still(10, 10, false)}, 0, zeroCentred()), Error);
  try {
    expectedDescriptors({still(40, 40, false)}, 50, zeroCentred());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_steps 40"), std::string::npos) << e.what();
  }
  world::RolloutEpisode wrong = still(50, 50, false);
  wrong.states = Eigen::MatrixXf::Zero(5, 50);  // not hopper's 11
  EXPECT_THROW(expectedDescriptors({wrong}, 50, zeroCentred()), Error);
}

TEST(ExpectedDescriptors, OfAControllerInTheSim) {
  // Standing still, the hopper falls after roughly 130 steps: each episode fills
  // floor(length / 10) of its 100 ten-step slots and scores 0 on the rest.
  EvalConfig config;
  config.rollout_episodes = 2;
  config.segment_length = 10;
  const world::ActionFn still_act = [](const float*, float* a) { a[0] = a[1] = a[2] = 0; };
  const ExpectedDescriptors e = policyDescriptors("hopper", still_act, config, zeroCentred(), 3);
  const auto rollouts = world::rolloutEpisodes("hopper", still_act, 2, 3);
  ASSERT_TRUE(rollouts[0].terminated && rollouts[1].terminated);
  EXPECT_EQ(e.slots, 200);
  EXPECT_EQ(e.described, rollouts[0].length() / 10 + rollouts[1].length() / 10);
  EXPECT_GT(e.described, 10);
  EXPECT_LT(e.described, 100);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(e.phi[c], 0.0);
    EXPECT_LE(e.phi[c], double(e.described) / e.slots);  // each described phi is at most 1
  }
}

TEST(Utilities, EachUserScoresThePolicyServingThem) {
  const std::vector<Eigen::Vector3d> phi = {{1.0, 0.0, 0.0}, {0.0, 0.5, 1.0}};
  Eigen::MatrixXd w(3, 3);
  w << 0.2, 0.3, 0.5,  //
      1.0, 0.0, 0.0,   //
      0.0, 0.5, 0.5;
  const Eigen::VectorXd u = userUtilities(phi, {0, 1, 1}, w);
  EXPECT_NEAR(u[0], 0.2, 1e-12);
  EXPECT_NEAR(u[1], 0.0, 1e-12);
  EXPECT_NEAR(u[2], 0.75, 1e-12);
  // One pooled policy for everyone: the same function.
  const Eigen::VectorXd pooled = userUtilities({phi[1]}, {0, 0, 0}, w);
  EXPECT_NEAR(pooled[0], 0.65, 1e-12);
}

TEST(Utilities, BadMapNamesTheUser) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(2, 3, 1.0 / 3);
  try {
    userUtilities({Eigen::Vector3d::Zero()}, {0, 1}, w);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("user 1: policy 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(userUtilities({Eigen::Vector3d::Zero()}, {0}, w), Error);
}

TEST(Welfare, WorstOffCountRoundsUp) {
  EXPECT_EQ(worstOffCount(30, 0.3), 9);
  EXPECT_EQ(worstOffCount(10, 0.3), 3);
  EXPECT_EQ(worstOffCount(5, 0.3), 2);
  EXPECT_EQ(worstOffCount(7, 0.3), 3);
  EXPECT_EQ(worstOffCount(1, 0.3), 1);
  EXPECT_EQ(worstOffCount(4, 1.0), 4);
  EXPECT_THROW(worstOffCount(4, 0.0), Error);
  EXPECT_THROW(worstOffCount(0, 0.3), Error);
}

TEST(Welfare, HandComputedProfile) {
  Eigen::VectorXd u(5);
  u << 0.8, 0.2, 1.0, 0.6, 0.4;
  const Welfare w = welfare(u, 0.3);
  EXPECT_NEAR(w.utilitarian, 0.6, 1e-12);
  EXPECT_EQ(w.worst_off, 2);                // ceil(1.5)
  EXPECT_NEAR(w.egalitarian, 0.3, 1e-12);   // (0.2 + 0.4) / 2
  EXPECT_NEAR(w.nash, 0.5210342169, 1e-9);  // (0.2 * 0.4 * 0.6 * 0.8 * 1)^(1/5)
}

TEST(Welfare, AZeroUtilityMakesNashZero) {
  Eigen::VectorXd u(3);
  u << 0.0, 0.5, 1.0;
  const Welfare w = welfare(u, 0.3);
  EXPECT_EQ(w.nash, 0.0);
  EXPECT_NEAR(w.utilitarian, 0.5, 1e-12);
  EXPECT_EQ(w.egalitarian, 0.0);
}

TEST(Welfare, NegativeOrNanUtilityNamesTheUser) {
  Eigen::VectorXd u(3);
  u << 0.5, -0.1, 1.0;
  try {
    welfare(u, 0.3);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("user 1"), std::string::npos) << e.what();
  }
  u[1] = std::nan("");
  EXPECT_THROW(welfare(u, 0.3), Error);
  EXPECT_THROW(welfare(Eigen::VectorXd(), 0.3), Error);
}

TEST(EvalConfig, ReadsEveryKey) {
  const Config c = Config::parse(
      "eval:\n  rollout_episodes: 20\n  segment_length: 50\n  egalitarian_fraction: 0.3\n"
      "  ks: [2, 3, 5]\n",
      "test");
  const EvalConfig e = evalConfigFrom(c.section("eval"));
  EXPECT_EQ(e.rollout_episodes, 20);
  EXPECT_EQ(e.segment_length, 50);
  EXPECT_DOUBLE_EQ(e.egalitarian_fraction, 0.3);
  EXPECT_EQ(e.ks, (std::vector<int>{2, 3, 5}));
  EXPECT_TRUE(c.unreadKeys().empty());
}

TEST(EvalConfig, BadValuesNameTheKey) {
  const auto fails_with = [](const std::string& yaml, const std::string& needle) {
    const Config c = Config::parse(yaml, "test");
    try {
      evalConfigFrom(c.section("eval"));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string rest = "  segment_length: 50\n  ks: [2]\n";
  fails_with("eval:\n  rollout_episodes: 20\n  egalitarian_fraction: 1.5\n" + rest,
             "egalitarian_fraction");
  fails_with("eval:\n  rollout_episodes: 0\n  egalitarian_fraction: 0.3\n" + rest,
             "rollout_episodes");
  fails_with("eval:\n  egalitarian_fraction: 0.3\n" + rest, "rollout_episodes: missing");
  fails_with("eval:\n  rollout_episodes: 20\n  egalitarian_fraction: 0.3\n  typo: 1\n" + rest,
             "typo");
}

}  // namespace
}  // namespace prec::eval
