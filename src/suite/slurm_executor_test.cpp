// The SLURM executor's pieces that need no cluster: the batch script maps array task i to
// the i-th unfinished job (run through bash with a stand-in for prec), the sbatch command
// line, the lookups run-job uses, progress.json, and the error naming a missing sbatch.
// The executor end to end on a real cluster is prec_learning's suite_slurm_test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "suite/slurm_executor.h"
#include "util/error.h"

namespace prec::suite {
namespace {

namespace fs = std::filesystem;

const std::string kTinySuite = std::string(PREC_TEST_ROOT) + "/config/suites/tiny.yaml";

class SlurmExecutor : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("prec_slurm_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    plan_ = planSuite(kTinySuite, (root_ / "out").string());
    config_.suite_path = kTinySuite;
    config_.prec_command = "/bin/echo";
  }
  void TearDown() override { fs::remove_all(root_); }

  std::vector<const PlannedJob*> allJobs() const {
    std::vector<const PlannedJob*> jobs;
    for (const PlannedJob& j : plan_.jobs) jobs.push_back(&j);
    return jobs;
  }

  fs::path root_;
  SuitePlan plan_;
  SlurmConfig config_;
};

std::string runShell(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  return out;
}

TEST_F(SlurmExecutor, TaskIRunsTheIthJobById) {
  ASSERT_EQ(plan_.jobs.size(), 12u);
  // Skip two jobs, as when they had finished: task i must then run the i-th of the others.
  std::vector<const PlannedJob*> jobs = allJobs();
  jobs.erase(jobs.begin() + 4);
  jobs.erase(jobs.begin());
  const fs::path script = root_ / "suite.sbatch";
  std::ofstream(script) << sbatchScript(plan_, jobs, config_);
  for (std::size_t task : {0ul, 3ul, jobs.size() - 1}) {
    const std::string out = runShell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " +
                                     script.string() + " 2>&1");
    EXPECT_EQ(out, "suite run-job " + fs::absolute(kTinySuite).string() + " --out " +
                       fs::absolute(plan_.out_dir).string() + " --id " + jobs[task]->id + "\n")
        << "task " << task;
  }
  const std::string text = sbatchScript(plan_, jobs, config_);
  EXPECT_NE(text.find("export OPENBLAS_NUM_THREADS=1"), std::string::npos) << text;
  // A task index past the array fails (set -u) instead of running some job.
  EXPECT_NE(
      runShell("SLURM_ARRAY_TASK_ID=10 bash " + script.string() + " >/dev/null 2>&1; echo $?"),
      "0\n");
}

TEST_F(SlurmExecutor, SbatchCommandIsOneArrayOfOneCpuTasksWithTheUsersOptionsLast) {
  config_.partition = "cpu";
  config_.sbatch_args = {"--time=01:00:00", "--account=lab"};
  const std::vector<std::string> cmd = sbatchCommand(plan_, "/x/suite.sbatch", 12, config_);
  ASSERT_GE(cmd.size(), 4u);
  EXPECT_EQ(cmd.front(), "sbatch");
  EXPECT_EQ(cmd.back(), "/x/suite.sbatch");
  auto has = [&](const std::string& a) {
    return std::find(cmd.begin(), cmd.end(), a) != cmd.end();
  };
  EXPECT_TRUE(has("--parsable"));
  EXPECT_TRUE(has("--array=0-11"));
  EXPECT_TRUE(has("--cpus-per-task=1"));
  EXPECT_TRUE(has("--ntasks=1"));
  EXPECT_TRUE(has("--partition=cpu"));
  EXPECT_EQ(cmd[cmd.size() - 3], "--time=01:00:00");
  EXPECT_EQ(cmd[cmd.size() - 2], "--account=lab");
  config_.partition = "";
  const std::vector<std::string> plain = sbatchCommand(plan_, "/x/suite.sbatch", 1, config_);
  EXPECT_EQ(std::count_if(plain.begin(), plain.end(),
                          [](const std::string& a) { return a.rfind("--partition", 0) == 0; }),
            0);
  EXPECT_THROW(sbatchCommand(plan_, "/x/suite.sbatch", 0, config_), Error);
}

TEST_F(SlurmExecutor, RunJobLookupsNameABadIndexOrId) {
  EXPECT_EQ(&plannedJobAt(plan_, 5), &plan_.jobs[5]);
  EXPECT_EQ(&plannedJobWithId(plan_, plan_.jobs[7].id), &plan_.jobs[7]);
  try {
    plannedJobAt(plan_, 12);
    FAIL() << "index 12 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--index 12"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plannedJobAt(plan_, -1), Error);
  try {
    plannedJobWithId(plan_, "feedfacefeedface");
    FAIL() << "unknown id accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("feedfacefeedface"), std::string::npos) << e.what();
  }
}

TEST_F(SlurmExecutor, ProgressFileReadsBackAndIsEmptyWhenAbsent) {
  const fs::path dir = root_ / "job";
  fs::create_directories(dir);
  EXPECT_EQ(readJobProgress(dir.string()).stage, "");
  EXPECT_EQ(readJobProgress(dir.string()).fraction, 0.0);
  std::ofstream(dir / "progress.json") << R"({"stage": "iql", "fraction": 0.25})";
  EXPECT_EQ(readJobProgress(dir.string()).stage, "iql");
  EXPECT_EQ(readJobProgress(dir.string()).fraction, 0.25);
}

TEST_F(SlurmExecutor, MissingSbatchIsAnErrorNamingIt) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (root_ / "empty").c_str(), 1);
  config_.prec_command = "/usr/bin/prec";
  try {
    submitSuiteToSlurm(plan_, config_);
    setenv("PATH", path.c_str(), 1);
    FAIL() << "submitted without sbatch";
  } catch (const Error& e) {
    setenv("PATH", path.c_str(), 1);
    EXPECT_NE(std::string(e.what()).find("'sbatch'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not on PATH"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root_ / "out" / "slurm")) << "wrote files before failing";
}

}  // namespace
}  // namespace prec::suite
