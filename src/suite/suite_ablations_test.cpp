// PREC's ablations (PREC-noSPR, PREC-noLeaky, PREC-noBoth) in the welfare suite, at the tiny
// scale: each runs as a job end to end on the fixture pool with PREC's fit schedule and K
// policies; PREC-noSPR's pool relabelling runs through its learned encoder with no SPR encoder;
// plan counts their rewards and names a bad K.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "learning/reward_models/reward_models_test_support.h"
#include "nn/blas.h"
#include "policy/relabel.h"
#include "suite/plan.h"
#include "util/error.h"

namespace prec::suite {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = PREC_TEST_ROOT;

const char* const kAblations[] = {"PREC-noSPR(2)", "PREC-noLeaky(2)", "PREC-noBoth(2)"};

class SuiteAblations : public ::testing::Test {
 protected:
  void SetUp() override {
    nn::setBlasThreads(1);
    root_ = fs::temp_directory_path() /
            ("prec_suite_ablations_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // config/suites/tiny.yaml's settings (the fixture pool, ci.yaml) with `methods`, one seed.
  fs::path writeSuite(const std::string& methods) const {
    const fs::path path = root_ / "ablations.yaml";
    std::ofstream(path) << "suite:\n"
                        << "  config: " << (kRoot / "config/ci.yaml").string() << "\n"
                        << "  overrides: {eval: {rollout_episodes: 2}}\n"
                        << "  descriptors: " << (kRoot / "config/descriptors.yaml").string()
                        << "\n  users: " << (kRoot / "config/users.yaml").string() << "\n"
                        << "  pools: " << (kRoot / "test/fixtures").string()
                        << "/tiny_pool_{env}.h5\n"
                        << "  stage_costs: " << (kRoot / "config/suites/stage_costs.yaml").string()
                        << "\n  methods: [" << methods << "]\n"
                        << "  envs: [hopper]\n  dists: [three_groups]\n  seeds: [0]\n"
                        << "  noise: [0]\n  labels_per_user: {hopper: [6]}\n  iql_steps: [20]\n"
                        << "  workers: 1\n";
    return path;
  }
  fs::path root_;
};

TEST_F(SuiteAblations, EachRunsAsAJobEndToEndOnTheFixture) {
  std::string methods;
  for (const char* m : kAblations) methods += (methods.empty() ? "" : ", ") + std::string(m);
  const SuitePlan plan = planSuite(writeSuite(methods).string(), root_ / "out");
  ASSERT_EQ(plan.jobs.size(), 3u);
  const learning::RewardModelConfig rmc =
      learning::rewardModelConfigFrom(Config::load((kRoot / "config/ci.yaml").string()));
  std::vector<JobResult> results;
  for (const PlannedJob& j : plan.jobs) {
    const std::string& method = j.inputs.job.method;
    // K policies, as PREC(2)'s estimate.
    EXPECT_EQ(expectedRewards(method, 6), 2) << method;
    const JobResult r = runJob(j.inputs, j.paths, j.estimate);
    EXPECT_TRUE(jobFinished(j.paths.job_dir)) << method;
    EXPECT_EQ(r.num_rewards, 2) << method;
    ASSERT_EQ(r.reward_of_user.size(), 6u) << method;
    for (int z : r.reward_of_user) EXPECT_TRUE(z == 0 || z == 1) << method;
    ASSERT_EQ(r.utilities.size(), 6u);
    for (double u : r.utilities) EXPECT_TRUE(std::isfinite(u) && u >= 0 && u <= 1) << method;
    // PREC's schedule: em.init_epochs + em.iterations x em.epochs_per_iteration per label.
    EXPECT_EQ(fitEpochs(method, rmc), fitEpochs("PREC(2)", rmc));
    EXPECT_EQ(r.work.at("fit_label_epochs"), 36.0 * fitEpochs("PREC(2)", rmc)) << method;
    EXPECT_EQ(r.work.at("iql_steps"), 20.0 * double(r.trained_rewards.size())) << method;
    results.push_back(r);
  }
  // The measured costs of these jobs, in stage_costs: form (fit_per_label_epoch per method).
  std::cout << measuredCostsYaml(results, "suite_ablations_test, tiny fixture");
}

TEST_F(SuiteAblations, NoSprRelabelsThePoolThroughItsLearnedEncoder) {
  const learning::SplitSet s = learning::makeSplitSet(learning::groupRecoverySpec(), 6);
  learning::RewardModelConfig c = learning::testRewardModelConfig();
  c.spr.hidden = {16};
  c.spr.latent = 8;
  auto model = learning::makeRewardModel("PREC-noSPR(2)", c);
  model->fit(s.trainInputs(), 1);
  const nn::Matrix none;
  // No SPR encoder is given: the model reads the raw states and actions.
  for (const nn::Index chunk : {nn::Index(7), nn::Index(4096)}) {
    const policy::RelabelledRewards r =
        policy::relabelRewards(*model, nullptr, s.states, s.actions, chunk, "noSPR");
    ASSERT_EQ(r.numClusters(), 2);
    for (int k = 0; k < 2; ++k) {
      const nn::Matrix direct = model->stepRewards(k, {none, s.states, s.actions});
      ASSERT_EQ(r.per_cluster[k].size(), std::size_t(direct.cols()));
      for (nn::Index i = 0; i < direct.cols(); ++i)
        ASSERT_NEAR(r.per_cluster[k][i], direct(0, i), 1e-5f) << k << " " << i;
    }
    EXPECT_NE(r.per_cluster[0], r.per_cluster[1]);
  }
}

TEST_F(SuiteAblations, PlanNamesABadK) {
  for (const std::string bad : {"PREC-noSPR(x)", "PREC-noSPR", "PREC-noLeaky(0)"}) {
    std::string e;
    try {
      planSuite(writeSuite(bad).string(), root_ / "o");
    } catch (const Error& err) {
      e = err.what();
    }
    EXPECT_NE(e.find("suite.methods"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find(bad.substr(0, bad.find('(')) + "(K): K '"), std::string::npos)
        << bad << ": " << e;
  }
  EXPECT_EQ(expectedRewards("PREC-noBoth(5)", 30), 5);
  EXPECT_EQ(expectedRewards("PREC-noLeaky(3)", 30), 3);
}

}  // namespace
}  // namespace prec::suite
