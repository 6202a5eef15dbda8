// The welfare suite at the tiny scale (config/suites/tiny.yaml: the fixture pool, ci.yaml, 20
// IQL steps): a job runs end to end; a job cancelled mid-IQL, or one whose checkpoints are
// removed, resumes to the result of an uninterrupted run bit for bit; a finished job is
// skipped; plan counts the jobs of the grid; a bad suite key is named; every suite file's keys
// are all read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "nn/blas.h"
#include "suite/executor.h"
#include "suite/plan.h"
#include "suite/report.h"
#include "suite/suite_config.h"
#include "util/config.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec::suite {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = PREC_TEST_ROOT;
const fs::path kSuites = kRoot / "config" / "suites";

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Suite : public ::testing::Test {
 protected:
  void SetUp() override {
    nn::setBlasThreads(1);
    root_ = fs::temp_directory_path() /
            ("prec_suite_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // A suite file in the test's folder: tiny.yaml's settings with `grid` (YAML keys of the
  // suite: section) replacing its methods, seeds, noise, budgets and steps.
  fs::path writeSuite(const std::string& name, const std::string& grid,
                      const std::string& overrides = "{eval: {rollout_episodes: 2}}") const {
    const fs::path path = root_ / (name + ".yaml");
    std::ofstream(path) << "suite:\n"
                        << "  config: " << (kRoot / "config/ci.yaml").string() << "\n"
                        << "  overrides: " << overrides << "\n"
                        << "  descriptors: " << (kRoot / "config/descriptors.yaml").string()
                        << "\n  users: " << (kRoot / "config/users.yaml").string() << "\n"
                        << "  pools: " << (kRoot / "test/fixtures").string()
                        << "/tiny_pool_{env}.h5\n"
                        << "  stage_costs: " << (kSuites / "stage_costs.yaml").string() << "\n"
                        << "  envs: [hopper]\n  dists: [three_groups]\n  workers: 2\n"
                        << grid;
    return path;
  }
  std::string oneJob(const std::string& method, const std::string& seeds = "[0]") const {
    return "  methods: [" + method + "]\n  seeds: " + seeds +
           "\n  noise: [0]\n  labels_per_user: {hopper: [6]}\n  iql_steps: [20]\n";
  }
  fs::path root_;
};

void expectSameResult(const JobResult& a, const JobResult& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.reward_of_user, b.reward_of_user);
  EXPECT_EQ(a.phi, b.phi);
  EXPECT_EQ(a.utilities, b.utilities);  // bit for bit
  EXPECT_EQ(a.utilitarian, b.utilitarian);
  EXPECT_EQ(a.egalitarian, b.egalitarian);
  EXPECT_EQ(a.nash, b.nash);
}

TEST_F(Suite, AJobRunsEndToEnd) {
  const SuitePlan plan = planSuite(writeSuite("prec", oneJob("PREC(2)")).string(), root_ / "out");
  ASSERT_EQ(plan.jobs.size(), 1u);
  const PlannedJob& j = plan.jobs[0];
  std::vector<std::string> stages;
  const JobResult r = runJob(j.inputs, j.paths, j.estimate, [&](const JobProgress& p) {
    if (stages.empty() || stages.back() != p.stage) stages.push_back(p.stage);
  });
  EXPECT_EQ(stages, (std::vector<std::string>{"labels", "spr", "fit", "iql", "welfare"}));
  EXPECT_TRUE(jobFinished(j.paths.job_dir));
  EXPECT_EQ(r.id, j.id);
  EXPECT_EQ(r.num_rewards, 2);
  ASSERT_EQ(r.user_ids.size(), 6u);
  ASSERT_EQ(r.utilities.size(), 6u);
  ASSERT_EQ(r.reward_of_user.size(), 6u);
  for (int z : r.reward_of_user) {
    EXPECT_TRUE(z == 0 || z == 1);
    EXPECT_TRUE(r.phi.count(z)) << "no E[phi] for the policy of reward " << z;
  }
  EXPECT_EQ(r.phi.size(), r.trained_rewards.size());
  double mean = 0;
  for (double u : r.utilities) {
    EXPECT_TRUE(std::isfinite(u) && u >= 0 && u <= 1) << u;
    mean += u / 6;
  }
  EXPECT_DOUBLE_EQ(r.utilitarian, mean);
  EXPECT_LE(r.egalitarian, r.utilitarian + 1e-12);
  EXPECT_EQ(r.worst_off, 2);  // ceil(0.3 x 6)
  for (const char* stage : {"labels", "spr", "fit", "relabel", "iql", "welfare"})
    EXPECT_GT(r.stage_seconds.count(stage), 0u) << stage;
  EXPECT_EQ(r.work.at("iql_steps"), 20.0 * double(r.trained_rewards.size()));
  EXPECT_EQ(r.work.at("labels"), 36.0);
  // The result file reads back as what was returned.
  expectSameResult(readJobResult(resultPath(j.paths.job_dir)), r);
}

TEST_F(Suite, ACancelledJobResumesToTheUninterruptedResult) {
  const fs::path suite = writeSuite("pooled", oneJob("Pooled"));
  const SuitePlan a = planSuite(suite.string(), root_ / "a");
  PlannedJob ref = a.jobs[0];
  const JobResult reference = runJob(ref.inputs, ref.paths);

  PlannedJob job = planSuite(suite.string(), root_ / "b").jobs[0];
  job.paths.cache_dir = ref.paths.cache_dir;  // the shared encoder
  std::atomic<bool> cancel{false};
  EXPECT_THROW(runJob(
                   job.inputs, job.paths, {},
                   [&](const JobProgress& p) {
                     if (p.note.find("step 10/") != std::string::npos) cancel = true;
                   },
                   &cancel),
               Cancelled);
  EXPECT_FALSE(jobFinished(job.paths.job_dir));
  EXPECT_TRUE(fs::exists(fs::path(job.paths.job_dir) / "iql" / "reward_0.ckpt"));
  EXPECT_FALSE(fs::exists(fs::path(job.paths.job_dir) / "iql" / "policy_0.bin"));
  const JobResult resumed = runJob(job.inputs, job.paths);
  expectSameResult(resumed, reference);
  EXPECT_EQ(bytes(fs::path(job.paths.job_dir) / "iql" / "policy_0.bin"),
            bytes(fs::path(ref.paths.job_dir) / "iql" / "policy_0.bin"));
  EXPECT_EQ(resumed.work.at("iql_steps"), 20.0);  // 10 before the cancel, 10 after

  // Removed stage checkpoints (the policy, its E[phi], the result) are redone to the same.
  for (const char* f : {"result.json", "iql/policy_0.bin", "welfare/phi_0.json"})
    fs::remove(fs::path(job.paths.job_dir) / f);
  expectSameResult(runJob(job.inputs, job.paths), reference);
  EXPECT_EQ(bytes(fs::path(job.paths.job_dir) / "iql" / "policy_0.bin"),
            bytes(fs::path(ref.paths.job_dir) / "iql" / "policy_0.bin"));
  // So is a removed fit (the model refits to the same rewards, seeded).
  for (const char* f : {"result.json", "fit/fit.json", "fit/rewards_0.bin"})
    fs::remove(fs::path(job.paths.job_dir) / f);
  expectSameResult(runJob(job.inputs, job.paths), reference);
}

TEST_F(Suite, SnapshotSelectionServesTheLatestCandidateThatFellLeast) {
  // Candidates every 5 of 20 steps; a gate that allows no fall, so the falls decide.
  const fs::path suite =
      writeSuite("select", oneJob("Pooled"),
                 "{eval: {rollout_episodes: 2}, gate: {max_termination_rate: 0.0},"
                 " snapshot_selection: {every: 5, episodes: 3, max_steps: 60}}");
  const PlannedJob j = planSuite(suite.string(), root_ / "out").jobs[0];
  const JobResult r = runJob(j.inputs, j.paths);
  const fs::path iql = fs::path(j.paths.job_dir) / "iql";
  std::ifstream in(iql / "selection_0.json");
  ASSERT_TRUE(in) << "no selection_0.json";
  std::stringstream text;
  text << in.rdbuf();
  const YAML::Node sel = YAML::Load(text.str());  // JSON is YAML
  ASSERT_EQ(sel["candidates"].size(), 4u);
  long expected = -1;
  int fewest = 1 << 30;
  for (std::size_t i = 0; i < 4; ++i) {
    const YAML::Node c = sel["candidates"][i];
    EXPECT_EQ(c["step"].as<long>(), 5 * long(i + 1));
    EXPECT_EQ(c["episodes"].as<int>(), 3);
    const int fell = c["ended_early"].as<int>();
    if (fell <= fewest) {  // the later step among equals
      fewest = fell;
      expected = c["step"].as<long>();
    }
  }
  EXPECT_EQ(sel["chosen_step"].as<long>(), expected);
  for (long step : {5, 10, 15, 20})
    EXPECT_FALSE(fs::exists(iql / ("candidate_0_" + std::to_string(step) + ".bin")));
  EXPECT_FALSE(fs::exists(iql / "reward_0.ckpt"));
  EXPECT_GT(r.work.at("selection_sim_steps"), 0.0);
  // Redone from a removed policy, the choice and the policy are the same.
  const std::string policy = bytes(iql / "policy_0.bin");
  for (const char* f : {"result.json", "iql/policy_0.bin", "welfare/phi_0.json"})
    fs::remove(fs::path(j.paths.job_dir) / f);
  expectSameResult(runJob(j.inputs, j.paths), r);
  EXPECT_EQ(bytes(iql / "policy_0.bin"), policy);
}

TEST_F(Suite, AFinishedJobIsSkippedAndTheReportNamesTheMissingCells) {
  const SuitePlan one = planSuite(writeSuite("one", oneJob("Pooled")).string(), root_ / "out");
  SuiteRunSummary s = runSuiteLocally(one, 2);
  EXPECT_EQ(s.finished, 1);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_EQ(s.failed, 0) << (s.errors.empty() ? "" : s.errors[0]);
  const fs::path result = resultPath(one.jobs[0].paths.job_dir);
  const auto written = fs::last_write_time(result);
  s = runSuiteLocally(planSuite(writeSuite("one", oneJob("Pooled")).string(), root_ / "out"), 2);
  EXPECT_EQ(s.finished, 0);
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(fs::last_write_time(result), written);

  // A wider grid over the same directory: seed 0 is the same job (same id), seed 1 missing.
  const SuitePlan two =
      planSuite(writeSuite("two", oneJob("Pooled", "[0, 1]")).string(), root_ / "out");
  ASSERT_EQ(two.jobs.size(), 2u);
  EXPECT_EQ(two.jobs[0].id, one.jobs[0].id);
  EXPECT_EQ(two.finishedCount(), 1);
  const std::string md = welfareReportMarkdown(two, "");
  EXPECT_NE(md.find("| Pooled | "), std::string::npos) << md;
  EXPECT_NE(md.find(" | 1/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1 of 2 jobs have not finished"), std::string::npos) << md;
  EXPECT_NE(md.find("Pooled hopper three_groups seed 1 noise 0 labels 6 steps 20"),
            std::string::npos)
      << md;
  const std::string status = statusText(two);
  EXPECT_NE(status.find("| Pooled | 2 | 1 | 0 | 0 | 1 |"), std::string::npos) << status;
  // The measured costs parse back through the stage_costs: loader.
  const std::string costs = measuredCostsYaml(finishedResults(two), "test");
  const StageCostsConfig c =
      stageCostsConfigFrom(Config::parse(costs, "measured").section("stage_costs"));
  EXPECT_GT(c.iql_per_step, 0);
  EXPECT_GT(c.fit_per_label_epoch.at("Pooled"), 0);
}

TEST_F(Suite, PlanCountsTheJobsOfTheGrid) {
  const SuitePlan tiny = planSuite((kSuites / "tiny.yaml").string(), root_ / "tiny");
  EXPECT_EQ(tiny.jobs.size(), 6u * 2u);  // 6 methods x 2 seeds
  const SuitePlan plan =
      planSuite(writeSuite("grid",
                           "  methods: [Pooled, PREC(2)]\n  seeds: [0, 1, 2]\n  noise: [0, 2]\n"
                           "  labels_per_user: {hopper: [3, 6]}\n  iql_steps: [10, 20]\n")
                    .string(),
                root_ / "grid");
  ASSERT_EQ(plan.jobs.size(), 2u * 3u * 2u * 2u * 2u);
  std::set<std::string> ids;
  int with_spr = 0;
  for (const PlannedJob& j : plan.jobs) {
    ids.insert(j.id);
    with_spr += j.estimate.at("spr") > 0;
    EXPECT_FALSE(j.finished);
    EXPECT_GT(j.estimatedSeconds(), 0);
  }
  EXPECT_EQ(ids.size(), plan.jobs.size()) << "two jobs share an id";
  EXPECT_EQ(with_spr, 1) << "every job shares one pool and spr: settings, so one encoder";
  // PREC(2) trains 2 policies where Pooled trains 1: twice the IQL estimate.
  EXPECT_DOUBLE_EQ(plan.jobs.back().estimate.at("iql"),
                   2 * plan.jobs[plan.jobs.size() / 2 - 1].estimate.at("iql"));
}

TEST_F(Suite, ABadSuiteKeyIsNamed) {
  const std::string good = oneJob("Pooled");
  std::string typo = good;
  typo.replace(typo.find("seeds"), 5, "sedes");
  std::string e = errorOf([&] { planSuite(writeSuite("typo", typo).string(), root_ / "o"); });
  EXPECT_NE(e.find("suite.seeds: missing"), std::string::npos) << e;
  e = errorOf(
      [&] { planSuite(writeSuite("extra", good + "  seed_list: [0]\n").string(), root_ / "o"); });
  EXPECT_NE(e.find("seed_list"), std::string::npos) << e;
  e = errorOf([&] { planSuite(writeSuite("method", oneJob("Poold")).string(), root_ / "o"); });
  EXPECT_NE(e.find("suite.methods"), std::string::npos) << e;
  EXPECT_NE(e.find("'Poold'"), std::string::npos) << e;
  e = errorOf([&] { planSuite(writeSuite("k", oneJob("PREC(x)")).string(), root_ / "o"); });
  EXPECT_NE(e.find("suite.methods"), std::string::npos) << e;
  EXPECT_NE(e.find("'x'"), std::string::npos) << e;
  std::string budget = good;
  budget.replace(budget.find("{hopper: [6]}"), 13, "{walker2d: [6]}");
  e = errorOf([&] { planSuite(writeSuite("budget", budget).string(), root_ / "o"); });
  EXPECT_NE(e.find("suite.labels_per_user"), std::string::npos) << e;
  EXPECT_NE(e.find("hopper"), std::string::npos) << e;
  std::string noise = good;
  noise.replace(noise.find("noise: [0]"), 10, "noise: [3]");
  e = errorOf([&] { planSuite(writeSuite("noise", noise).string(), root_ / "o"); });
  EXPECT_NE(e.find("suite.noise"), std::string::npos) << e;
}

// Every key of every suite and cost file is read by its loader (the suite files are outside
// the folders config_keys_test scans).
TEST_F(Suite, EveryKeyOfEverySuiteFileIsRead) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kSuites)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const Config c = Config::load(entry.path().string());
    if (c.hasSection("stage_costs"))
      stageCostsConfigFrom(c.section("stage_costs"));
    else
      suiteConfigFrom(c.section("suite"), kSuites.string());
    std::string unread;
    for (const auto& [key, origin] : c.unreadKeys()) unread += " " + key;
    EXPECT_TRUE(unread.empty()) << entry.path() << ":" << unread;
  }
  EXPECT_GE(files, 3);
}

}  // namespace
}  // namespace prec::suite
