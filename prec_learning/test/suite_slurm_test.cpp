// The SLURM executor of `prec suite run` on a real single-node cluster: the test runs under
// scripts/slurm-test-cluster (registered that way in CMakeLists.txt), which starts munged,
// slurmctld and slurmd and exports SLURM_CONF. The tiny suite goes through the executor, is
// interrupted (the array is scancelled, its tasks stop at a checkpoint), resumed, and must
// then equal the local executor's results exactly; a broken job must come back as failed
// with its error.txt. Without a running cluster every test fails: none is skipped.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "suite/job.h"
#include "suite/plan.h"
#include "util/error.h"

extern char** environ;

namespace prec::suite {
namespace {

namespace fs = std::filesystem;

const std::string kTinySuite = std::string(PREC_TEST_ROOT) + "/config/suites/tiny.yaml";

// Runs a shell command line and returns (exit status, stdout + stderr).
std::pair<int, std::string> shell(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::pair<int, std::string> prec(const std::string& args) {
  return shell(std::string(PREC_CLI) + " " + args);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One scratch directory for the whole file: the tests build on each other in order.
const fs::path& scratch() {
  static const fs::path dir = [] {
    std::string tmpl = (fs::temp_directory_path() / "prec_suite_slurm.XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    return fs::path(tmpl);
  }();
  return dir;
}

int finishedJobs(const fs::path& out) {
  int n = 0;
  if (!fs::exists(out / "jobs")) return 0;
  for (const auto& e : fs::directory_iterator(out / "jobs"))
    if (fs::exists(e.path() / "result.json")) ++n;
  return n;
}

TEST(SuiteSlurm, TheTestClusterIsUp) {
  const char* conf = std::getenv("SLURM_CONF");
  ASSERT_NE(conf, nullptr) << "SLURM_CONF is not set: run this test through "
                              "scripts/slurm-test-cluster -- <this binary>";
  const auto [status, out] = shell("sinfo --noheader --Node --format '%N %t'");
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("localhost idle"), std::string::npos) << out;
}

TEST(SuiteSlurm, MissingSbatchIsNamed) {
  // PATH is emptied for prec alone (env finds prec by its absolute path).
  const auto [status, out] =
      shell("env PATH=/nonexistent " + std::string(PREC_CLI) + " suite run " + kTinySuite +
            " --executor slurm --quiet --out " + (scratch() / "no_sbatch").string());
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("'sbatch'"), std::string::npos) << out;
  EXPECT_NE(out.find("not on PATH"), std::string::npos) << out;
}

TEST(SuiteSlurm, RunJobNamesABadIndexOrId) {
  const std::string out_dir = " --out " + (scratch() / "bad").string();
  {
    const auto [status, out] = prec("suite run-job " + kTinySuite + out_dir + " --index 12");
    EXPECT_EQ(status, 1) << out;
    EXPECT_NE(out.find("--index 12 is not a job"), std::string::npos) << out;
  }
  {
    const auto [status, out] = prec("suite run-job " + kTinySuite + out_dir + " --id 0123abcd");
    EXPECT_EQ(status, 1) << out;
    EXPECT_NE(out.find("--id 0123abcd is not a job"), std::string::npos) << out;
  }
  {
    const auto [status, out] = prec("suite run-job " + kTinySuite + out_dir);
    EXPECT_EQ(status, 1) << out;
    EXPECT_NE(out.find("exactly one of --index N and --id ID"), std::string::npos) << out;
  }
}

// Starts `prec ARGS` in the background with its output in `log`; returns its pid.
pid_t spawnPrec(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv = {const_cast<char*>(PREC_CLI)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, PREC_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

TEST(SuiteSlurm, TinySuiteEqualsTheLocalExecutorAfterAnInterruptAndResume) {
  const fs::path local = scratch() / "local", slurm = scratch() / "slurm";
  {
    const auto [status, out] = prec("suite run " + kTinySuite + " --quiet --out " + local.string());
    ASSERT_EQ(status, 0) << out;
  }
  ASSERT_EQ(finishedJobs(local), 12);

  // Interrupt the SLURM run once the first job has finished: the array is scancelled and the
  // run ends with the others not (all) done.
  const fs::path log = scratch() / "slurm_interrupted.log";
  const pid_t pid = spawnPrec(
      {"suite", "run", kTinySuite, "--executor", "slurm", "--quiet", "--out", slurm.string()}, log);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (finishedJobs(slurm) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_GT(finishedJobs(slurm), 0) << readFile(log);
  kill(pid, SIGINT);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  const std::string interrupted = readFile(log);
  ASSERT_TRUE(WIFEXITED(wstatus)) << interrupted;
  EXPECT_EQ(WEXITSTATUS(wstatus), 130) << interrupted;
  EXPECT_NE(interrupted.find("submitted SLURM array"), std::string::npos) << interrupted;
  EXPECT_NE(interrupted.find("run the same command again to resume"), std::string::npos)
      << interrupted;
  const int after_interrupt = finishedJobs(slurm);
  EXPECT_LT(after_interrupt, 12) << "every job finished before the interrupt reached them";
  {
    const auto [status, out] = shell("squeue --noheader --format %A");
    EXPECT_EQ(status, 0) << out;
    EXPECT_EQ(out, "") << "tasks left in the queue after the interrupt";
  }

  // Resume: the unfinished jobs in a second array.
  {
    const auto [status, out] =
        prec("suite run " + kTinySuite + " --executor slurm --quiet --out " + slurm.string());
    ASSERT_EQ(status, 0) << out;
    EXPECT_NE(out.find(msg("12 jobs: ", after_interrupt, " finished before, ", 12 - after_interrupt,
                           " finished now, 0 failed")),
              std::string::npos)
        << out;
  }
  EXPECT_TRUE(fs::exists(slurm / "slurm" / "suite.sbatch"));
  EXPECT_TRUE(fs::exists(slurm / "slurm" / "array.json"));
  EXPECT_FALSE(fs::is_empty(slurm / "slurm" / "logs"));

  // Same jobs (same ids), same numbers: every draw is seeded and each task, like each
  // local thread, runs one BLAS thread, so the results are equal bit for bit.
  const SuitePlan local_plan = planSuite(kTinySuite, local.string());
  const SuitePlan slurm_plan = planSuite(kTinySuite, slurm.string());
  ASSERT_EQ(local_plan.jobs.size(), 12u);
  ASSERT_EQ(slurm_plan.jobs.size(), 12u);
  for (std::size_t i = 0; i < local_plan.jobs.size(); ++i) {
    const PlannedJob& a = local_plan.jobs[i];
    const PlannedJob& b = slurm_plan.jobs[i];
    ASSERT_EQ(a.id, b.id);
    const JobResult ra = readJobResult(resultPath(a.paths.job_dir));
    const JobResult rb = readJobResult(resultPath(b.paths.job_dir));
    SCOPED_TRACE(a.id + " " + a.inputs.job.method + " seed " + std::to_string(a.inputs.job.seed));
    EXPECT_EQ(ra.utilitarian, rb.utilitarian);
    EXPECT_EQ(ra.egalitarian, rb.egalitarian);
    EXPECT_EQ(ra.nash, rb.nash);
    EXPECT_EQ(ra.utilities, rb.utilities);
    EXPECT_EQ(ra.reward_of_user, rb.reward_of_user);
    EXPECT_EQ(ra.phi, rb.phi);
    EXPECT_EQ(ra.worst_off, rb.worst_off);
  }
}

TEST(SuiteSlurm, AFailingJobComesBackWithItsErrorTxt) {
  const fs::path slurm = scratch() / "slurm";
  ASSERT_EQ(finishedJobs(slurm), 12) << "needs the finished suite of the previous test";
  // Break one job: its labels.h5 is a directory, so reading the labels fails.
  const SuitePlan plan = planSuite(kTinySuite, slurm.string());
  const PlannedJob& broken = plan.jobs[3];
  fs::remove_all(broken.paths.job_dir);
  fs::create_directories(fs::path(broken.paths.job_dir) / "labels.h5");

  const auto [status, out] =
      prec("suite run " + kTinySuite + " --executor slurm --quiet --out " + slurm.string());
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("12 jobs: 11 finished before, 0 finished now, 1 failed"), std::string::npos)
      << out;
  const fs::path error_txt = fs::path(broken.paths.job_dir) / "error.txt";
  ASSERT_TRUE(fs::exists(error_txt)) << out;
  std::string error = readFile(error_txt);
  while (!error.empty() && error.back() == '\n') error.pop_back();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(out.find("job " + broken.id + " ("), std::string::npos) << out;
  EXPECT_NE(out.find(error), std::string::npos) << "error.txt: " << error << "\n" << out;
}

// Removes the scratch directory when every test passed (kept for a look otherwise).
class RemoveScratchOnSuccess : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) fs::remove_all(scratch());
  }
};
const auto* const kRemoveScratch = ::testing::AddGlobalTestEnvironment(new RemoveScratchOnSuccess);

}  // namespace
}  // namespace prec::suite
