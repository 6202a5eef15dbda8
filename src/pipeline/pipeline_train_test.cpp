// The training pipeline end to end at the tiny test scale: a run on the fixture pool, bad
// requests refused before any work, and a run killed with SIGKILL mid-IQL that resumes to
// policies bit-identical to an uninterrupted run's.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "data/label_io.h"
#include "deploy/bundle.h"
#include "deploy/manifest.h"
#include "deploy/signing.h"
#include "pipeline/run_dir.h"
#include "pipeline/train.h"
#include "util/error.h"

namespace prec::pipeline {
namespace {

namespace fs = std::filesystem;

const std::string kFixtures = std::string(PREC_TEST_ROOT) + "/test/fixtures";
// The tiny test scale (its gate profile is test-only: 200 IQL steps cannot train a policy
// that passes the deployable thresholds).
const std::string kConfig = std::string(PREC_TEST_ROOT) + "/config/ci.yaml";

// Random labels (seeded) of `users` users on every segment row of the fixture pool: the
// pipeline needs labels, not meaningful ones.
std::string writeLabels(const fs::path& dir, int users, int segments) {
  data::LabelSet set;
  set.meta.env = "hopper";
  set.meta.pool = kFixtures + "/tiny_pool_hopper.h5";
  std::mt19937_64 rng(5);
  for (int u = 0; u < users; ++u) {
    set.user_ids.push_back("user" + std::to_string(u));
    for (int s = 0; s < segments; ++s) {
      set.user.push_back(u);
      set.segment.push_back(s);
      set.value.push_back((rng() % 2) ? 1.0f : 0.0f);
      set.weight.push_back(1.0f);
    }
  }
  fs::create_directories(dir);
  const std::string path = (dir / "labels.h5").string();
  data::saveLabels(path, set);
  return path;
}

class PipelineTrain : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("prec_pipeline_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    labels_ = writeLabels(root_, 6, 6);
    keys_ = deploy::generateKeyPair((root_ / "keys").string());
    signing_ =
        "deploy: {signing_key: " + keys_.secret_key + ", public_keys: [" + keys_.public_key + "]}";
  }
  void TearDown() override { fs::remove_all(root_); }
  TrainRequest request(const std::string& name) const {
    TrainRequest r;
    r.run_dir = (root_ / name).string();
    r.config_path = kConfig;
    r.env = "hopper";
    r.k = 2;
    r.pool_path = kFixtures + "/tiny_pool_hopper.h5";
    r.labels_path = labels_;
    r.config_yaml = "{" + signing_ + "}";
    return r;
  }
  static std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static std::string errorOf(const TrainRequest& r) {
    try {
      checkRequest(r);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  fs::path root_;
  std::string labels_;
  deploy::KeyPairFiles keys_;
  std::string signing_;  // the deploy: overrides that sign with this test's key
};

TEST_F(PipelineTrain, BadRequestsAreRefusedNamingTheFieldAndValue) {
  TrainRequest r = request("bad");
  r.k = 0;
  EXPECT_NE(errorOf(r).find("k: 0"), std::string::npos) << errorOf(r);
  r.k = 7;
  EXPECT_NE(errorOf(r).find("k: 7 is larger than the 6 users"), std::string::npos) << errorOf(r);
  r = request("bad");
  r.env = "humanoid";
  EXPECT_NE(errorOf(r).find("humanoid"), std::string::npos) << errorOf(r);
  r = request("bad");
  r.pool_path = "/nonexistent/pool.h5";
  EXPECT_NE(errorOf(r).find("pool_path: '/nonexistent/pool.h5'"), std::string::npos);
  r = request("bad");
  r.labels_path.clear();
  r.labels_db = "/nonexistent/labels.db";
  EXPECT_NE(errorOf(r).find("labels_db: '/nonexistent/labels.db'"), std::string::npos);
  r = request("bad");
  r.config_yaml = "{iql: {stpes: 3}}";
  EXPECT_NE(errorOf(r).find("iql.stpes"), std::string::npos) << errorOf(r);
  EXPECT_EQ(errorOf(request("good")), "");
}

TEST_F(PipelineTrain, WritesASignedBundleThatVerifiesWithTheDeployersKey) {
  TrainRequest r = request("run");
  r.config_yaml = "{iql: {steps: 50, hidden: [32, 32]}, " + signing_ + "}";
  int last_stage_reports = 0;
  double last_progress = -1;
  bool monotone = true;
  const TrainResult result = train(r, [&](const TrainProgress& p) {
    monotone = monotone && p.progress >= last_progress - 1e-9;
    last_progress = p.progress;
    if (p.stage == "bundle") ++last_stage_reports;
  });
  EXPECT_TRUE(monotone);
  EXPECT_DOUBLE_EQ(last_progress, 1.0);
  EXPECT_EQ(last_stage_reports, 1);
  EXPECT_TRUE(result.validated) << result.verdict;
  ASSERT_FALSE(result.bundle_dir.empty());
  const deploy::BundleVerdict v =
      deploy::verifyBundle(result.bundle_dir, {deploy::loadPublicKey(keys_.public_key)});
  EXPECT_TRUE(v.accepted) << v.summary();
  const deploy::Manifest m =
      deploy::loadBundle(result.bundle_dir, {deploy::loadPublicKey(keys_.public_key)});
  EXPECT_EQ(m.k, 2);
  EXPECT_EQ(m.env, "hopper");
  std::size_t users = 0;
  for (const deploy::ClusterManifest& c : m.clusters) users += c.users.size();
  EXPECT_EQ(users, 6u);
  // Snapshot selection (config/ci.yaml, every 100 steps) had one candidate in 50 steps, the
  // last step's, and each cluster serves the candidate its selection file names.
  for (int c = 0; c < 2; ++c) {
    const RunDir dir(r.run_dir);
    ASSERT_TRUE(fs::exists(dir.selection(c))) << "cluster " << c;
    const auto j = nlohmann::json::parse(readText(dir.selection(c)));
    EXPECT_EQ(j.at("candidates").size(), 1u);
    EXPECT_EQ(j.at("chosen_step").get<long>(), 50);
    EXPECT_EQ(bytes(dir.policy(c)), bytes(dir.snapshot(c, 50)));
  }
  // Another key does not verify it.
  const deploy::KeyPairFiles other = deploy::generateKeyPair((root_ / "other").string());
  EXPECT_FALSE(
      deploy::verifyBundle(result.bundle_dir, {deploy::loadPublicKey(other.public_key)}).accepted);
  // A signing key that is missing is an error, never an unsigned bundle.
  TrainRequest nokey = request("nokey");
  nokey.config_yaml = "{iql: {steps: 20, hidden: [16]}, deploy: {signing_key: /nonexistent/k.key}}";
  EXPECT_THROW(train(nokey), Error);
  EXPECT_FALSE(fs::exists(RunDir(nokey.run_dir).bundle()));
}

TEST_F(PipelineTrain, AClusterThatFailsTheGateIsWithheldFromTheBundle) {
  // A reward margin no policy reaches: every cluster fails, so every cluster is withheld
  // (deploy.failed_clusters: withhold), its head bundled and its policy not, and the bundle,
  // serving nothing, is refused.
  TrainRequest r = request("withheld");
  r.config_yaml =
      "{iql: {steps: 20, hidden: [16]}, gate: {reward_margin: 1.0e9}, " + signing_ + "}";
  const TrainResult result = train(r);
  EXPECT_FALSE(result.validated) << result.verdict;
  ASSERT_EQ(result.clusters.size(), 2u);
  for (const ClusterOutcome& c : result.clusters) {
    EXPECT_TRUE(c.withheld) << "cluster " << c.cluster;
    EXPECT_NE(c.failed_check.find("reward_margin"), std::string::npos) << c.failed_check;
  }
  const deploy::BundleVerdict v =
      deploy::verifyBundle(result.bundle_dir, {deploy::loadPublicKey(keys_.public_key)});
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.failed_check, "served") << v.summary();
  const deploy::Manifest m =
      deploy::manifestFromJson(readText(fs::path(result.bundle_dir) / "manifest.json"));
  for (const deploy::ClusterManifest& c : m.clusters) {
    EXPECT_TRUE(c.withheld);
    EXPECT_FALSE(c.policy.has_value());
    EXPECT_TRUE(c.head.has_value());
  }
}

TEST_F(PipelineTrain, AResumedRunKeepsTheConfigItStartedWith) {
  // The run's config file changes after it started; the resume trains with the snapshot in the
  // run directory, so it does not train the 40-step candidates the new file asks for.
  const fs::path config = root_ / "run_config.yaml";
  auto write = [&](const std::string& iql) {
    std::ofstream(config) << "base: " << kConfig << "\niql: " << iql << "\n";
  };
  write("{steps: 20, hidden: [16]}");
  TrainRequest r = request("kept");
  r.config_path = config.string();
  const TrainResult first = train(r);
  write("{steps: 40, hidden: [32]}");
  r.resume = true;
  const TrainResult second = train(r);
  EXPECT_EQ(second.assignment, first.assignment);
  const RunDir dir(r.run_dir);
  EXPECT_TRUE(fs::exists(dir.snapshot(0, 20)));
  EXPECT_FALSE(fs::exists(dir.snapshot(0, 40))) << "the resume read the changed config file";
}

TEST_F(PipelineTrain, KilledMidIqlResumesToBitIdenticalPolicies) {
  // Checkpoints every 50 of 400 steps, so the kill lands between two of them.
  const std::string kSteps =
      "{iql: {steps: 400, checkpoint_every: 50, hidden: [64, 64]}, " + signing_ + "}";
  TrainRequest whole = request("whole");
  whole.config_yaml = kSteps;
  const TrainResult a = train(whole);
  ASSERT_EQ(a.assignment.size(), 6u);

  TrainRequest killed = request("killed");
  killed.config_yaml = kSteps;
  const RunDir dir(killed.run_dir);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the run to kill: it never returns on its own before the kill
    try {
      train(killed);
    } catch (...) {
    }
    _exit(0);
  }
  // Kill it once cluster 0 has written an IQL step checkpoint but before its policy.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(dir.iqlCheckpoint(0)) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(fs::exists(dir.iqlCheckpoint(0))) << "no IQL checkpoint within the deadline";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";

  EXPECT_THROW(train(killed), Error);  // a second start without resume is refused
  killed.resume = true;
  const TrainResult b = train(killed);
  EXPECT_EQ(b.assignment, a.assignment);
  for (int c = 0; c < 2; ++c)
    EXPECT_EQ(bytes(RunDir(whole.run_dir).policy(c)), bytes(dir.policy(c))) << "cluster " << c;
}

TEST_F(PipelineTrain, CancelledMidIqlStopsSoonAndResumesBitIdentically) {
  // No step checkpoint inside the run: the cancel itself must checkpoint where it stopped.
  const std::string kSteps =
      "{iql: {steps: 600, checkpoint_every: 0, hidden: [64, 64]}, " + signing_ + "}";
  TrainRequest whole = request("whole");
  whole.config_yaml = kSteps;
  train(whole);

  TrainRequest cancelled = request("cancelled");
  cancelled.config_yaml = kSteps;
  std::atomic<bool> cancel{false};
  long step_at_cancel = -1, last_step = -1;
  EXPECT_THROW(train(
                   cancelled,
                   [&](const TrainProgress& p) {
                     if (p.stage != "iql") return;
                     last_step = std::lround(p.stage_progress * 600);
                     if (p.cluster == 0 && last_step >= 200 && !cancel) {
                       step_at_cancel = last_step;
                       cancel = true;
                     }
                   },
                   &cancel),
               Cancelled);
  ASSERT_GE(step_at_cancel, 200);
  EXPECT_LT(last_step, step_at_cancel + 300) << "the cancel was not seen within a few slices";
  EXPECT_TRUE(fs::exists(RunDir(cancelled.run_dir).iqlCheckpoint(0)));
  cancelled.resume = true;
  train(cancelled);
  for (int c = 0; c < 2; ++c)
    EXPECT_EQ(bytes(RunDir(whole.run_dir).policy(c)), bytes(RunDir(cancelled.run_dir).policy(c)))
        << "cluster " << c;
}

}  // namespace
}  // namespace prec::pipeline
