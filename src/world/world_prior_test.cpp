// The planner's prior: the linear policy file, ARS training and the closed-loop planner.
#include "util/eigen_warnings.h"  // before Eigen: GCC 12's false avx512 warning

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "util/error.h"
#include "world/ars.h"
#include "world/linear_policy.h"
#include "world/planner_mppi.h"
#include "world/planner_task.h"

namespace prec::world {
namespace {

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "prec_prior_" + name + ".yaml";
}

LinearPolicy samplePolicy() {
  LinearPolicy p = zeroPolicy("hopper", 11, 3);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 11; ++i) p.weights(j, i) = 0.1 * (j + 1) - 0.01 * i;
  for (int i = 0; i < 11; ++i) {
    p.obs_mean[i] = 0.5 - 0.1 * i;
    p.obs_std[i] = 0.2 + 0.3 * i;
  }
  return p;
}

TEST(LinearPolicy, ActsAsWeightsTimesNormalisedObservation) {
  LinearPolicy p = samplePolicy();
  Eigen::VectorXd obs = Eigen::VectorXd::LinSpaced(11, -1.0, 1.0);
  Eigen::VectorXd expected = p.weights * ((obs - p.obs_mean).array() / p.obs_std.array()).matrix();
  EXPECT_TRUE(p.act(obs).isApprox(expected, 1e-12));
  EXPECT_THROW(p.act(Eigen::VectorXd::Zero(10)), Error);
}

TEST(LinearPolicy, SaveLoadRoundTripsBitExactly) {
  LinearPolicy p = samplePolicy();
  const std::string path = tempPath("roundtrip");
  saveLinearPolicy(p, path, {{"trained_by", "a test"}});
  LinearPolicy q = loadLinearPolicy(path);
  EXPECT_EQ(q.env, "hopper");
  EXPECT_EQ(q.weights, p.weights);
  EXPECT_EQ(q.obs_mean, p.obs_mean);
  EXPECT_EQ(q.obs_std, p.obs_std);
  std::remove(path.c_str());
}

void expectLoadError(const std::string& text, const std::string& needle) {
  const std::string path = tempPath("bad");
  std::ofstream(path) << text;
  try {
    loadLinearPolicy(path);
    ADD_FAILURE() << "no error for: " << text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(LinearPolicy, BadFilesNameTheField) {
  expectLoadError("env: hopper\nobs_dim: 2\nact_dim: 1\nmean: [0, 0]\nstd: [1, 1]\n", "'weights'");
  expectLoadError("env: hopper\nobs_dim: 2\nact_dim: 1\nmean: [0]\nstd: [1, 1]\nweights: [1, 2]\n",
                  "'mean' has 1 values, expected 2");
  expectLoadError(
      "env: hopper\nobs_dim: 2\nact_dim: 1\nmean: [0, 0]\nstd: [1, 0]\nweights: [1, 2]\n",
      "'std'[1] is 0");
  expectLoadError(
      "env: hopper\nobs_dim: 2\nact_dim: 1\nmean: [0, x]\nstd: [1, 1]\nweights: [1, 2]\n",
      "'mean'[1] is not a number");
  expectLoadError("env: hopper\nobs_dim: 0\nact_dim: 1\n", "'obs_dim' is 0");
  expectLoadError("[unclosed", "cannot read policy");
}

ArsConfig tinyArs(int threads) {
  ArsConfig s;
  s.iterations = 6;
  s.directions = 4;
  s.top = 2;
  s.step = 0.02;
  s.noise = 0.03;
  s.reward_shift = 1.0;
  s.max_steps = 200;
  s.eval_every = 3;
  s.eval_episodes = 2;
  s.threads = threads;
  s.seed = 7;
  return s;
}

TEST(Ars, SameSeedGivesTheSamePolicyWhateverTheThreadCount) {
  LinearPolicy one = trainArs("hopper", tinyArs(1), {});
  LinearPolicy two = trainArs("hopper", tinyArs(2), {});
  EXPECT_EQ(one.weights, two.weights);
  EXPECT_EQ(one.obs_mean, two.obs_mean);
  EXPECT_FALSE(one.weights.isZero()) << "training should move the weights";
  ArsConfig other = tinyArs(2);
  other.seed = 8;
  EXPECT_NE(trainArs("hopper", other, {}).weights, two.weights);
}

TEST(Ars, ReportsEveryIterationAndEvaluatesOnSchedule) {
  std::vector<ArsReport> reports;
  trainArs("hopper", tinyArs(2),
           [&](const ArsReport& r, const LinearPolicy&) { reports.push_back(r); });
  ASSERT_EQ(reports.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(reports[i].iteration, i + 1);
    EXPECT_EQ(reports[i].evaluated, (i + 1) % 3 == 0);
    if (i > 0) {
      EXPECT_GT(reports[i].env_steps, reports[i - 1].env_steps);
    }
  }
}

TEST(Ars, ImprovesTheHopperOverTheZeroPolicy) {
  // 40 iterations of the paper's hopper settings (~1 s): the zero policy falls at once.
  ArsConfig s = tinyArs(2);
  s.iterations = 40;
  s.directions = 8;
  s.top = 4;
  s.step = 0.01;
  s.noise = 0.025;
  s.max_steps = 300;
  auto env = makeEnv("hopper");
  const double zero = runPolicyEpisode(*env, zeroPolicy("hopper", 11, 3), 3, 300).env_return;
  const LinearPolicy p = trainArs("hopper", s, {});
  const double trained = runPolicyEpisode(*env, p, 3, 300).env_return;
  EXPECT_GT(trained, zero + 50) << "zero policy " << zero << ", trained " << trained;
}

TEST(Ars, RejectsBadSettingsByName) {
  ArsConfig s = tinyArs(1);
  s.top = 5;
  try {
    checkArsSettings(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'top' is 5"), std::string::npos) << e.what();
  }
}

TEST(PlannerWithPrior, NominalOnlyAppliesThePriorAction) {
  // One sample = the nominal, whose residual starts at zero: the action is clip(prior(obs)).
  auto env = makeEnv("hopper");
  env->reset(1);
  LinearPolicy p = samplePolicy();
  PlannerConfig s;
  s.horizon = 10;
  s.knots = 3;
  s.samples = 1;
  s.substeps = 2;
  s.euler = true;
  s.threads = 1;
  MppiPlanner planner(env->model(), env->dt(), s, &p);
  PlannerTask task("hopper", TaskWeights{}, TaskStyle{});
  Eigen::VectorXd a = planner.act(env->data(), task);
  Eigen::VectorXd expected = p.act(env->observation()).cwiseMax(-1.0).cwiseMin(1.0);
  EXPECT_TRUE(a.isApprox(expected, 1e-12)) << a.transpose() << " vs " << expected.transpose();
}

TEST(PlannerWithPrior, ResidualDecayShrinksTheWarmStart) {
  // Same seed and state, so both planners keep the same best candidate; the kept residual is
  // then carried over whole (decay 1), halved (0.5) or dropped (0).
  auto env = makeEnv("hopper");
  env->reset(2);
  LinearPolicy p = samplePolicy();
  PlannerTask task("hopper", TaskWeights{}, TaskStyle{2.0, 1.1, 0.0, 1.0, 1.0});
  std::vector<std::vector<double>> nominals;
  for (double decay : {1.0, 0.5, 0.0}) {
    PlannerConfig s;
    s.horizon = 10;
    s.knots = 3;
    s.samples = 8;
    s.noise = 0.3;
    s.temperature = 0.0;
    s.substeps = 2;
    s.euler = true;
    s.threads = 1;
    s.residual_decay = decay;
    MppiPlanner planner(env->model(), env->dt(), s, &p);
    planner.reset(5);
    planner.act(env->data(), task);
    nominals.push_back(planner.nominal());
  }
  double kept = 0;
  for (std::size_t q = 0; q < nominals[0].size(); ++q) {
    EXPECT_DOUBLE_EQ(nominals[1][q], 0.5 * nominals[0][q]);
    EXPECT_EQ(nominals[2][q], 0.0);
    kept += std::abs(nominals[0][q]);
  }
  EXPECT_GT(kept, 0.0) << "a noisy candidate should have won, or the test shows nothing";
}

TEST(PlannerWithPrior, RejectsAPriorOfAnotherShape) {
  auto env = makeEnv("hopper");
  LinearPolicy p = zeroPolicy("ant", 27, 8);
  EXPECT_THROW(MppiPlanner(env->model(), env->dt(), PlannerConfig{}, &p), Error);
}

}  // namespace
}  // namespace prec::world
