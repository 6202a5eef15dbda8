// IqlTrainer end to end on tiny tasks: a one-step bandit whose best action is known, the
// value fixed point r / (1 - gamma) (terminals cut it to r), a checkpointed run resumed
// bit for bit, and the config loader, dataset builder and reward scaling.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "data/pool.h"
#include "policy/iql.h"
#include "policy/iql_test_support.h"

namespace prec::policy {
namespace {

namespace fs = std::filesystem;
using testing::banditBestAction;
using testing::banditDataset;
using testing::paperIqlConfig;

fs::path tempPath(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("prec_iql_" + std::to_string(getpid()) + "_" + name);
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

IqlConfig smallConfig(long steps) {
  IqlConfig c = paperIqlConfig();
  c.steps = steps;
  c.batch = 128;
  c.hidden = {64, 64};
  return c;
}

TEST(IqlConfig, PaperValuesAndKeyNamingErrors) {
  const IqlConfig c = paperIqlConfig();
  EXPECT_EQ(c.steps, 100000);
  EXPECT_EQ(c.batch, 256);
  EXPECT_DOUBLE_EQ(c.expectile, 0.7);
  EXPECT_DOUBLE_EQ(c.temperature, 3.0);
  EXPECT_EQ(c.hidden, (std::vector<int>{256, 256, 256}));

  const Config typo = Config::parse(
      "iql: {steps: 1, batch: 1, lr: 1, gamma: 0.9, expectile: 0.7, temperature: 3,"
      " weight_clip: 100, polyak: 0.005, hidden: [4], seed: 0, checkpoint_every: 0,"
      " actor_lr_schedule: cosine, normalize_states: true, reward_scaling: none,"
      " log_std_min: -5, log_std_max: 2, expectle: 0.8}",
      "typo.yaml");
  try {
    iqlConfigFrom(typo.section("iql"));
    FAIL() << "an unknown key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expectle"), std::string::npos) << e.what();
  }
  IqlConfig bad = c;
  bad.expectile = 1.5;
  try {
    bad.validate();
    FAIL() << "expectile 1.5 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("iql.expectile: value 1.5"), std::string::npos)
        << e.what();
  }
}

TEST(IqlDataset, FromPoolKeepsOneColumnPerTransitionAndTerminalsNotTimeouts) {
  data::Pool pool;
  pool.env = "hopper";
  pool.obs_dim = 2;
  pool.act_dim = 1;
  pool.observations = {0, 1, 2, 3, 4, 5};
  pool.next_observations = {2, 3, 4, 5, 6, 7};
  pool.actions = {0.1f, -0.2f, 1.0f};
  pool.rewards = {1, 2, 3};
  pool.terminals = {0, 1, 0};
  pool.timeouts = {0, 0, 1};
  pool.episodes = {{0, 2, data::Tier::kRandom, 3}, {2, 1, data::Tier::kExpert, 3}};
  const IqlDataset d = iqlDatasetFrom(pool, {5, 6, 7});
  EXPECT_EQ(d.size(), 3);
  EXPECT_EQ(d.states(1, 2), 5);
  EXPECT_EQ(d.next_states(0, 1), 4);
  EXPECT_EQ(d.actions(0, 2), 1.0f);
  EXPECT_EQ(d.rewards(0, 1), 6);  // the given rewards, not the pool's
  EXPECT_EQ(d.terminals(0, 1), 1);
  EXPECT_EQ(d.terminals(0, 2), 0);  // a timeout is not a terminal
  // Returns 11 and 7: return_range scales by 1000 / 4.
  EXPECT_DOUBLE_EQ(rewardScaleOf(d, "return_range").scale, 250.0);
  EXPECT_DOUBLE_EQ(rewardScaleOf(d, "return_range").shift, 0.0);
  // nonnegative_return_range shifts by -min = -5 first: rewards 0, 1, 2, returns 1 and 2, so
  // r' = (r - 5) * 1000 / 1, and the smallest step reward becomes 0.
  const RewardScale nonneg = rewardScaleOf(d, "nonnegative_return_range");
  EXPECT_DOUBLE_EQ(nonneg.scale, 1000.0);
  EXPECT_DOUBLE_EQ(nonneg.shift, -5000.0);
  EXPECT_DOUBLE_EQ(5 * nonneg.scale + nonneg.shift, 0.0);
  EXPECT_THROW(iqlDatasetFrom(pool, {1, 2}), Error);
  pool.actions[1] = 1.5f;
  try {
    iqlDatasetFrom(pool, {5, 6, 7});
    FAIL() << "an action outside [-1, 1] was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

TEST(IqlTrainer, BanditFindsTheKnownBestAction) {
  // The behaviour is uniform; the best action is +-0.6 depending on s0. The AWR weights
  // must move the deterministic action there (the behaviour's mean action is 0).
  // Every step is terminal, so a reward shift only offsets Q: the test keeps the IQL
  // reference's multiply-only return_range.
  const IqlDataset data = banditDataset(4000, 2, 1, 11);
  IqlConfig config = smallConfig(2500);
  config.reward_scaling = "return_range";
  IqlTrainer trainer(data, config);
  trainer.runSteps(2500);
  Policy policy = trainer.policy();
  double err = 0, baseline = 0;
  const int probes = 41;
  for (int i = 0; i < probes; ++i) {
    const float obs[2] = {-1.0f + 2.0f * i / (probes - 1), 0.3f};
    float a = 0;
    policy.act(obs, &a);
    err += std::abs(a - banditBestAction(obs[0]));
    baseline += std::abs(banditBestAction(obs[0]));
  }
  err /= probes;
  baseline /= probes;
  EXPECT_LT(err, 0.1) << "mean |a - a*| (the behaviour mean scores " << baseline << ")";
  EXPECT_TRUE(std::isfinite(trainer.lastLosses().q));
}

TEST(IqlTrainer, ValueReachesTheDiscountedFixedPointAndTerminalsStopIt) {
  // Constant reward 1, gamma 0.5: V = 1 / (1 - 0.5) = 2 without terminals, 1 with them.
  for (const bool terminal : {false, true}) {
    IqlDataset d = banditDataset(512, 2, 1, 12);
    d.rewards.setOnes();
    d.terminals.setConstant(terminal ? 1.0f : 0.0f);
    IqlConfig c = smallConfig(1500);
    c.gamma = 0.5;
    c.reward_scaling = "none";
    IqlTrainer trainer(d, c);
    trainer.runSteps(1500);
    EXPECT_NEAR(trainer.lastLosses().mean_v, terminal ? 1.0 : 2.0, 0.1)
        << (terminal ? "terminal" : "non-terminal");
  }
}

TEST(IqlTrainer, ResumedFromACheckpointIsBitIdentical) {
  const IqlDataset data = banditDataset(1000, 3, 2, 13);
  const IqlConfig c = smallConfig(40);
  const fs::path mid = tempPath("mid.ckpt"), a = tempPath("a.ckpt"), b = tempPath("b.ckpt");

  IqlTrainer straight(data, c);
  straight.runSteps(15);
  straight.saveCheckpoint(mid.string());
  straight.runSteps(25);
  straight.saveCheckpoint(a.string());

  IqlTrainer resumed(data, c);
  resumed.runSteps(3);  // its own state must be replaced entirely
  resumed.loadCheckpoint(mid.string());
  EXPECT_EQ(resumed.stepsDone(), 15);
  resumed.runSteps(25);
  resumed.saveCheckpoint(b.string());

  EXPECT_EQ(straight.stepsDone(), resumed.stepsDone());
  EXPECT_EQ(straight.lastLosses().value, resumed.lastLosses().value);
  EXPECT_EQ(straight.lastLosses().actor, resumed.lastLosses().actor);
  const std::string bytesA = readBytes(a), bytesB = readBytes(b);
  ASSERT_FALSE(bytesA.empty());
  EXPECT_TRUE(bytesA == bytesB) << "checkpoints after 40 steps differ";

  // A trainer of another shape refuses the file, naming the field.
  IqlConfig other = c;
  other.batch = 64;
  IqlTrainer wrong(data, other);
  try {
    wrong.loadCheckpoint(mid.string());
    FAIL() << "a checkpoint of another batch size was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("batch"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(mid.string()), std::string::npos) << e.what();
  }
  for (const fs::path& p : {mid, a, b}) fs::remove(p);
}

TEST(IqlTrainer, ActorLearningRateDecaysToZeroOnACosine) {
  const IqlDataset data = banditDataset(300, 2, 1, 14);
  IqlConfig c = smallConfig(10);
  c.hidden = {8};
  IqlTrainer trainer(data, c);
  std::vector<double> lrs;
  trainer.runSteps(10, [&](long, const IqlLosses& l) { lrs.push_back(l.actor_lr); });
  ASSERT_EQ(lrs.size(), 10u);
  EXPECT_DOUBLE_EQ(lrs[0], c.lr);
  EXPECT_NEAR(lrs[5], c.lr * 0.5, 1e-12);  // halfway
  EXPECT_LT(lrs[9], 0.03 * c.lr);
  for (std::size_t i = 1; i < lrs.size(); ++i) EXPECT_LT(lrs[i], lrs[i - 1]);
}

}  // namespace
}  // namespace prec::policy
