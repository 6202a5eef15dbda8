// The validation gate with fake policies on hopper: each broken policy fails exactly its own
// check; empty clusters are reported; the report shows every check; the gate: loader.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "deploy/gate.h"
#include "util/error.h"

namespace prec::deploy {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

GateConfig tinyGate() {
  GateConfig c;
  c.rollout_episodes = 3;
  c.rollout_max_steps =
      40;  // zero or small actions keep the hopper up this long; full torque does not
  c.rollout_seed = 0;
  c.max_termination_rate = 0.2;
  c.min_heldout_accuracy = 0.6;
  c.heldout_share = 0.2;
  c.reward_margin = 0.0;
  return c;
}

// 20 pool transitions whose actions all have a[0] = 0.05: the fake reward r = a[0] has pool
// mean 0.05.
PoolTransitions tinyPool() {
  PoolTransitions p;
  p.states = Eigen::MatrixXf::Random(11, 20) * 0.1f;
  p.actions = Eigen::MatrixXf::Zero(3, 20);
  p.actions.row(0).setConstant(0.05f);
  return p;
}

world::ActionFn constantAct(float a0, float a1, float a2) {
  return [=](const float*, float* a) {
    a[0] = a0;
    a[1] = a1;
    a[2] = a2;
  };
}

// A well-behaved fake: a = (0.1, 0, 0) everywhere, reward r = a[0], 8 of 10 held-out labels.
GateCluster good(int index) {
  GateCluster c;
  c.index = index;
  c.users = {"u" + std::to_string(2 * index), "u" + std::to_string(2 * index + 1)};
  c.policy_batch = [](const Eigen::MatrixXf& s, Eigen::MatrixXf& a) {
    a.setZero(3, s.cols());
    a.row(0).setConstant(0.1f);
  };
  c.policy_act = constantAct(0.1f, 0, 0);
  c.reward = [](const Eigen::MatrixXf&, const Eigen::MatrixXf& a) -> Eigen::VectorXf {
    return a.row(0).transpose();
  };
  c.heldout = {0.8, 8, 10};
  return c;
}

std::vector<std::string> failedChecks(const ClusterGateResult& r) {
  std::vector<std::string> out;
  for (const ValidationCheck& c : r.validation.checks)
    if (!c.passed) out.push_back(c.name);
  return out;
}

const ValidationCheck& checkNamed(const ClusterGateResult& r, const std::string& name) {
  for (const ValidationCheck& c : r.validation.checks)
    if (c.name == name) return c;
  throw std::runtime_error("no check " + name);
}

class Gate : public ::testing::Test {
 protected:
  ClusterGateResult runOne(const GateCluster& c) {
    const GateResult r = runGate(tinyGate(), "hopper", pool_, {c});
    EXPECT_EQ(r.clusters.size(), 1u);
    return r.clusters.front();
  }
  PoolTransitions pool_ = tinyPool();
};

TEST_F(Gate, AGoodPolicyPassesEveryCheckInOrder) {
  const ClusterGateResult r = runOne(good(0));
  ASSERT_EQ(r.validation.checks.size(), 6u);
  const std::vector<std::string> order = {kCheckActionsFinite,  kCheckActionsInBounds,
                                          kCheckRolloutsFinite, kCheckTerminationRate,
                                          kCheckRewardMargin,   kCheckHeldOutAccuracy};
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(r.validation.checks[i].name, order[i]);
  EXPECT_TRUE(failedChecks(r).empty());
  EXPECT_TRUE(r.validation.passed);
  EXPECT_EQ(r.firstFailed(), nullptr);
  EXPECT_NEAR(checkNamed(r, kCheckRewardMargin).value, 0.05, 1e-6);  // 0.1 - 0.05
  EXPECT_EQ(checkNamed(r, kCheckTerminationRate).value, 0.0);
}

TEST_F(Gate, NanOnAPoolStateFailsActionsFiniteOnly) {
  GateCluster c = good(0);
  c.policy_batch = [](const Eigen::MatrixXf& s, Eigen::MatrixXf& a) {
    a.setZero(3, s.cols());
    a(2, 7) = kNaN;
  };
  const ClusterGateResult r = runOne(c);
  EXPECT_EQ(failedChecks(r), std::vector<std::string>{kCheckActionsFinite});
  EXPECT_EQ(checkNamed(r, kCheckActionsFinite).value, 1.0);
  EXPECT_NE(checkNamed(r, kCheckActionsFinite).detail.find("state 7, action[2]"),
            std::string::npos);
  EXPECT_FALSE(r.validation.passed);
}

TEST_F(Gate, AnActionOutsideTheBoundsFailsActionsInBoundsOnly) {
  GateCluster c = good(0);
  c.policy_batch = [](const Eigen::MatrixXf& s, Eigen::MatrixXf& a) {
    a.setZero(3, s.cols());
    a(1, 3) = 1.5f;
  };
  const ClusterGateResult r = runOne(c);
  EXPECT_EQ(failedChecks(r), std::vector<std::string>{kCheckActionsInBounds});
  EXPECT_NEAR(checkNamed(r, kCheckActionsInBounds).value, 0.5, 1e-6);
}

TEST_F(Gate, NanInTheSimFailsRolloutsFiniteOnly) {
  GateCluster c = good(0);
  auto calls = std::make_shared<int>(0);
  c.policy_act = [calls](const float*, float* a) {
    a[0] = 0.1f;
    a[1] = a[2] = 0;
    if ((*calls)++ % 4 == 3) a[0] = kNaN;  // every episode ends at its step 3
  };
  const ClusterGateResult r = runOne(c);
  EXPECT_EQ(failedChecks(r), std::vector<std::string>{kCheckRolloutsFinite});
  EXPECT_EQ(checkNamed(r, kCheckRolloutsFinite).value, 3.0);
  EXPECT_NE(checkNamed(r, kCheckRolloutsFinite).detail.find("step 3: action[0]"),
            std::string::npos);
}

TEST_F(Gate, APolicyThatFallsAtOnceFailsTerminationRateOnly) {
  GateCluster c = good(0);
  c.policy_act = constantAct(1, 1, 1);  // the hopper falls within ~25 steps
  const ClusterGateResult r = runOne(c);
  EXPECT_EQ(failedChecks(r), std::vector<std::string>{kCheckTerminationRate});
  EXPECT_EQ(checkNamed(r, kCheckTerminationRate).value, 1.0);
}

TEST_F(Gate, ARewardBelowThePoolsFailsRewardMarginOnly) {
  GateCluster c = good(0);
  c.policy_act = constantAct(0, 0, 0);  // r = 0 per step vs the pool's 0.05
  const ClusterGateResult r = runOne(c);
  EXPECT_EQ(failedChecks(r), std::vector<std::string>{kCheckRewardMargin});
  EXPECT_NEAR(checkNamed(r, kCheckRewardMargin).value, -0.05, 1e-6);
  // The margin is a threshold: 0.1 per step is not enough when 0.06 above the pool is asked.
  GateConfig strict = tinyGate();
  strict.reward_margin = 0.06;
  const GateResult s = runGate(strict, "hopper", pool_, {good(0)});
  EXPECT_EQ(failedChecks(s.clusters[0]), std::vector<std::string>{kCheckRewardMargin});
}

TEST_F(Gate, LowHeldOutAccuracyFailsHeldOutOnly) {
  GateCluster c = good(0);
  c.heldout = {0.4, 4, 10};
  const ClusterGateResult r = runOne(c);
  EXPECT_EQ(failedChecks(r), std::vector<std::string>{kCheckHeldOutAccuracy});
  EXPECT_EQ(checkNamed(r, kCheckHeldOutAccuracy).value, 0.4);
  // No label to score is a failure, not a pass.
  c.heldout = {};
  EXPECT_EQ(failedChecks(runOne(c)), std::vector<std::string>{kCheckHeldOutAccuracy});
  EXPECT_TRUE(std::isnan(checkNamed(runOne(c), kCheckHeldOutAccuracy).value));
}

TEST_F(Gate, EmptyClustersAreReportedAndDoNotBlockTheVerdict) {
  GateCluster empty;
  empty.index = 1;
  const GateResult r = runGate(tinyGate(), "hopper", pool_, {good(0), empty});
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.emptyClusters(), std::vector<int>{1});
  EXPECT_TRUE(r.clusters[1].empty);
  EXPECT_FALSE(r.clusters[1].validation.passed);
  EXPECT_TRUE(r.clusters[1].validation.checks.empty());
  // An empty cluster given a policy (the deployer keeps it) is validated like the others.
  GateCluster kept = good(1);
  kept.users.clear();
  kept.heldout = {};
  const GateResult k = runGate(tinyGate(), "hopper", pool_, {good(0), kept});
  EXPECT_TRUE(k.passed);
  EXPECT_EQ(k.clusters[1].validation.checks.size(), 6u);
  EXPECT_EQ(failedChecks(k.clusters[1]), std::vector<std::string>{kCheckHeldOutAccuracy});
}

TEST_F(Gate, OneFailingServedClusterFailsTheVerdict) {
  GateCluster bad = good(1);
  bad.heldout = {0.5, 5, 10};
  const GateResult r = runGate(tinyGate(), "hopper", pool_, {good(0), bad});
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(r.clusters[0].validation.passed);
  ASSERT_NE(r.clusters[1].firstFailed(), nullptr);
  EXPECT_EQ(r.clusters[1].firstFailed()->name, kCheckHeldOutAccuracy);
}

TEST_F(Gate, MissingOrMisshapenCallbacksNameTheCluster) {
  GateCluster c = good(3);
  c.reward = {};
  try {
    runGate(tinyGate(), "hopper", pool_, {c});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cluster 3"), std::string::npos) << e.what();
  }
  c = good(2);
  c.policy_batch = [](const Eigen::MatrixXf& s, Eigen::MatrixXf& a) { a.setZero(2, s.cols()); };
  EXPECT_THROW(runGate(tinyGate(), "hopper", pool_, {c}), Error);
  EXPECT_THROW(runGate(tinyGate(), "hopper", PoolTransitions{}, {good(0)}), Error);
}

TEST_F(Gate, ReportShowsEveryCheckUsersAndWelfare) {
  GateCluster bad = good(1);
  bad.heldout = {0.5, 5, 10};
  GateCluster empty;
  empty.index = 2;
  const GateResult r = runGate(tinyGate(), "hopper", pool_, {good(0), bad, empty});
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "prec_gate_report_test.md";
  writeValidationReport(path.string(), tinyGate(), r,
                        {{"PREC(3)", 0.61, 0.42, 0.58}, {"Pooled | all", 0.5, 0.3, 0.45}});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(path);
  const std::string md = text.str();
  for (const char* needle :
       {"verdict: **FAIL**", "## Cluster 0: PASS", "## Cluster 1: FAIL",
        "## Cluster 2: not validated (empty)", "Users (2): u0, u1", "Users (0): none",
        "empty clusters (no users after EM): 2",
        "| heldout_accuracy | 0.6 | 0.5 | FAIL | 5 of 10 held-out labels predicted |",
        "| termination_rate | 0.2 | 0 | pass |", "No policy was evaluated.",
        "| PREC(3) | 0.61 | 0.42 | 0.58 |", "Pooled \\| all"})
    EXPECT_NE(md.find(needle), std::string::npos) << needle << "\n" << md;
  EXPECT_THROW(writeValidationReport("/nonexistent-dir/report.md", tinyGate(), r), Error);
}

// Policy 0 acts (0.1, 0, 0), policy 1 (0.3, 0, 0.2), the pool (0.05, 0, 0); cluster 2 has none.
TEST_F(Gate, ActionDistancesCompareEveryPolicyPairAndThePoolsActions) {
  GateCluster other = good(1);
  other.policy_batch = [](const Eigen::MatrixXf& s, Eigen::MatrixXf& a) {
    a.setZero(3, s.cols());
    a.row(0).setConstant(0.3f);
    a.row(2).setConstant(0.2f);
  };
  other.policy_act = constantAct(0.3f, 0, 0.2f);
  GateCluster empty;
  empty.index = 2;
  const GateResult r = runGate(tinyGate(), "hopper", pool_, {good(0), other, empty});
  ASSERT_EQ(r.action_distance.rows(), 3);
  EXPECT_NEAR(r.action_distance(0, 1), (0.2 + 0.2) / 3, 1e-6);
  EXPECT_NEAR(r.action_distance(1, 0), r.action_distance(0, 1), 0);
  EXPECT_EQ(r.action_distance(0, 0), 0.0);
  EXPECT_NEAR(r.pool_action_distance[0], 0.05 / 3, 1e-6);
  EXPECT_NEAR(r.pool_action_distance[1], (0.25 + 0.2) / 3, 1e-6);
  EXPECT_TRUE(std::isnan(r.action_distance(2, 0)));
  EXPECT_TRUE(std::isnan(r.pool_action_distance[2]));
  const std::string md = validationReport(tinyGate(), r);
  for (const char* needle : {"## How differently the policies act",
                             "| 0 | 0 | 0.1333 | n/a | 0.01667 |", "| 2 | n/a | n/a | n/a | n/a |"})
    EXPECT_NE(md.find(needle), std::string::npos) << needle << "\n" << md;
  EXPECT_THROW(meanAbsActionDistance(Eigen::MatrixXf::Zero(3, 2), Eigen::MatrixXf::Zero(3, 3)),
               Error);
}

TEST(PoolTransitionsFrom, ColumnsAreThePoolsRows) {
  data::Pool pool;
  pool.env = "hopper";
  pool.obs_dim = 2;
  pool.act_dim = 1;
  pool.observations = {1, 2, 3, 4, 5, 6};
  pool.actions = {-1, 0, 1};
  pool.rewards = {0, 0, 0};
  const PoolTransitions t = poolTransitions(pool);
  ASSERT_EQ(t.states.rows(), 2);
  ASSERT_EQ(t.states.cols(), 3);
  EXPECT_EQ(t.states(0, 1), 3.0f);
  EXPECT_EQ(t.states(1, 2), 6.0f);
  EXPECT_EQ(t.actions(0, 2), 1.0f);
  pool.actions.pop_back();
  EXPECT_THROW(poolTransitions(pool), Error);
}

TEST(PoolTransitionsFrom, CarryEachTransitionsTierAndSegmentMembership) {
  data::Pool pool;
  pool.env = "hopper";
  pool.obs_dim = 1;
  pool.act_dim = 1;
  pool.segment_length = 2;
  pool.observations.assign(7, 0.f);
  pool.actions.assign(7, 0.f);
  pool.rewards.assign(7, 0.f);
  pool.episodes = {{0, 2, data::Tier::kRandom, 0}, {2, 5, data::Tier::kExpert, 0}};
  pool.segment_starts = {2, 4};  // transition 6, the expert episode's tail, is in no segment
  const PoolTransitions t = poolTransitions(pool);
  const std::vector<data::Tier> tiers = {
      data::Tier::kRandom, data::Tier::kRandom, data::Tier::kExpert, data::Tier::kExpert,
      data::Tier::kExpert, data::Tier::kExpert, data::Tier::kExpert};
  EXPECT_EQ(t.tier, tiers);
  EXPECT_EQ(t.in_segment, (std::vector<std::uint8_t>{0, 0, 1, 1, 1, 1, 0}));
}

// The reward_margin detail names each tier's and each segment group's own mean, so a tier the
// users never labelled that lifts the pool mean is visible in the report.
TEST_F(Gate, RewardMarginDetailBreaksThePoolMeanDownByTierAndLabelling) {
  PoolTransitions pool = tinyPool();  // a[0] = 0.05 everywhere
  pool.tier.assign(20, data::Tier::kExpert);
  pool.in_segment.assign(20, 1);
  for (int i = 0; i < 5; ++i) {  // five random-tier transitions outside every segment
    pool.actions(0, i) = 0.85f;
    pool.tier[i] = data::Tier::kRandom;
    pool.in_segment[i] = 0;
  }
  const GateResult r = runGate(tinyGate(), "hopper", pool, {good(0)});
  const ValidationCheck& margin = checkNamed(r.clusters.front(), kCheckRewardMargin);
  // pool mean (5 x 0.85 + 15 x 0.05) / 20 = 0.25 > the policy's 0.1: the margin fails
  EXPECT_FALSE(margin.passed);
  EXPECT_NEAR(margin.value, 0.1 - 0.25, 1e-6);
  for (const std::string needle :
       {"vs 0.25 over the pool", "pool by tier: random 0.85 (5 steps), expert 0.05 (15 steps)",
        "inside labelling segments 0.05 (15 steps), outside them (never labelled) 0.85 (5 steps)"})
    EXPECT_NE(margin.detail.find(needle), std::string::npos) << needle << "\n" << margin.detail;
  // without the optional vectors the detail is the plain comparison
  const ValidationCheck plain = checkNamed(runOne(good(0)), kCheckRewardMargin);
  EXPECT_EQ(plain.detail.find("pool by tier"), std::string::npos) << plain.detail;
  pool.tier.pop_back();
  EXPECT_THROW(runGate(tinyGate(), "hopper", pool, {good(0)}), Error);
}

TEST(GateConfig, ReadsEveryKeyAndNamesBadOnes) {
  const std::string ok =
      "gate:\n  rollout_episodes: 20\n  rollout_max_steps: 1000\n  rollout_seed: 7\n"
      "  max_termination_rate: 0.1\n  min_heldout_accuracy: 0.6\n  heldout_share: 0.2\n"
      "  reward_margin: 0.0\n";
  const Config c = Config::parse(ok, "test");
  const GateConfig g = gateConfigFrom(c.section("gate"));
  EXPECT_EQ(g.rollout_episodes, 20);
  EXPECT_EQ(g.rollout_max_steps, 1000);
  EXPECT_EQ(g.rollout_seed, 7u);
  EXPECT_DOUBLE_EQ(g.max_termination_rate, 0.1);
  EXPECT_DOUBLE_EQ(g.heldout_share, 0.2);
  EXPECT_TRUE(c.unreadKeys().empty());
  const auto fails_with = [](const std::string& yaml, const std::string& needle) {
    const Config bad = Config::parse(yaml, "test");
    try {
      gateConfigFrom(bad.section("gate"));
      ADD_FAILURE() << yaml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = ok;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  fails_with(replace("heldout_share: 0.2", "heldout_share: 0"), "heldout_share");
  fails_with(replace("max_termination_rate: 0.1", "max_termination_rate: 1.5"),
             "max_termination_rate");
  fails_with(replace("rollout_episodes: 20", "rollout_episodes: 0"), "rollout_episodes");
  fails_with(replace("  reward_margin: 0.0\n", ""), "reward_margin: missing");
  fails_with(ok + "  min_accuracy: 0.5\n", "min_accuracy");
}

}  // namespace
}  // namespace prec::deploy
