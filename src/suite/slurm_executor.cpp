#include "suite/slurm_executor.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "nn/blas.h"
#include "pipeline/run_dir.h"
#include "util/error.h"

extern char** environ;

namespace prec::suite {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr auto kSqueuePeriod = std::chrono::seconds(5);  // gentle on a shared controller
constexpr auto kDiskPeriod = std::chrono::milliseconds(500);
constexpr auto kProgressWritePeriod = std::chrono::seconds(2);
// After a scancel: how long the tasks get to stop at a checkpoint before we stop waiting.
constexpr auto kCancelGrace = std::chrono::seconds(120);
// squeue failing this many times in a row (the controller unreachable) ends the wait.
constexpr int kSqueueFailuresAllowed = 12;

struct CommandResult {
  int status = -1;     // exit status; -1 when it did not exit normally
  std::string output;  // stdout and stderr
};

// Runs argv[0] (looked up on PATH) without a shell, capturing its stdout and stderr.
CommandResult runCommand(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe(fds) != 0) throw Error(msg("pipe for ", argv[0], ": errno ", errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw Error(msg("cannot run ", argv[0], ": errno ", rc));
  }
  CommandResult result;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0)
      result.output.append(buf, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR)
      break;
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

bool onPath(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && access((fs::path(dir) / tool).c_str(), X_OK) == 0) return true;
  return false;
}

void requireTools(const std::vector<std::string>& tools) {
  for (const std::string& tool : tools)
    if (!onPath(tool))
      throw Error(msg("the SLURM executor needs '", tool,
                      "', which is not on PATH (SLURM's client tools: sbatch, squeue, scancel; "
                      "Debian package slurm-client)"));
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

fs::path slurmDir(const SuitePlan& plan) {
  return fs::absolute(fs::path(plan.out_dir) / "slurm");
}
fs::path arrayRecord(const SuitePlan& plan) {
  return slurmDir(plan) / "array.json";
}
fs::path taskLog(const SuitePlan& plan, const std::string& array_id, std::size_t task) {
  return slurmDir(plan) / "logs" / msg(array_id, "_", task, ".out");
}
fs::path progressFile(const std::string& job_dir) {
  return fs::path(job_dir) / "progress.json";
}
fs::path errorFile(const std::string& job_dir) {
  return fs::path(job_dir) / "error.txt";
}

// The array's tasks still in the queue: task index -> state (PENDING, RUNNING, ...). Empty
// once every task has left it, also when the controller has already forgotten the array.
// Throws prec::Error with squeue's output when squeue fails for another reason.
std::map<std::size_t, std::string> queuedTasks(const std::string& array_id) {
  const CommandResult r =
      runCommand({"squeue", "--noheader", "--array", "--jobs", array_id, "--format", "%K %T"});
  std::map<std::size_t, std::string> tasks;
  if (r.status != 0) {
    if (r.output.find("Invalid job id") != std::string::npos) return tasks;
    throw Error(
        msg("squeue --jobs ", array_id, " failed (status ", r.status, "): ", trim(r.output)));
  }
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string index, state;
    if (!(fields >> index >> state)) continue;
    // A pending range is one line ("[3-11]" with --array unrolled it is one line per task).
    if (!index.empty() && std::all_of(index.begin(), index.end(), ::isdigit))
      tasks[std::stoul(index)] = state;
  }
  return tasks;
}

bool settledOnDisk(const PlannedJob& job) {
  return jobFinished(job.paths.job_dir) || fs::exists(errorFile(job.paths.job_dir));
}

}  // namespace

std::string sbatchScript(const SuitePlan& plan, const std::vector<const PlannedJob*>& jobs,
                         const SlurmConfig& config) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# One task of a job array over the unfinished jobs of " << config.suite_path
    << ": task i runs\n# JOB_IDS[i] with `prec suite run-job`. Written and submitted by `prec "
       "suite run --executor slurm`.\n"
    << "set -euo pipefail\n"
    << "export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1\n"
    << "JOB_IDS=(";
  for (std::size_t i = 0; i < jobs.size(); ++i) s << (i % 8 ? " " : "\n  ") << jobs[i]->id;
  s << "\n)\n"
    << "exec " << shellQuote(config.prec_command) << " suite run-job "
    << shellQuote(fs::absolute(config.suite_path).string()) << " --out "
    << shellQuote(fs::absolute(plan.out_dir).string())
    << " --id \"${JOB_IDS[$SLURM_ARRAY_TASK_ID]}\"\n";
  return s.str();
}

std::vector<std::string> sbatchCommand(const SuitePlan& plan, const std::string& script_path,
                                       std::size_t tasks, const SlurmConfig& config) {
  if (tasks == 0) throw Error("sbatch: an array needs at least one task");
  std::vector<std::string> cmd = {
      "sbatch",
      "--parsable",
      msg("--array=0-", tasks - 1),
      msg("--job-name=prec-", fs::path(config.suite_path).stem().string()),
      "--ntasks=1",
      "--cpus-per-task=1",
      "--output=" + (slurmDir(plan) / "logs" / "%A_%a.out").string()};
  if (!config.partition.empty()) cmd.push_back("--partition=" + config.partition);
  cmd.insert(cmd.end(), config.sbatch_args.begin(), config.sbatch_args.end());
  cmd.push_back(script_path);
  return cmd;
}

SlurmSubmission submitSuiteToSlurm(const SuitePlan& plan, const SlurmConfig& config) {
  requireTools({"sbatch", "squeue", "scancel"});
  if (config.prec_command.empty() || !fs::path(config.prec_command).is_absolute())
    throw Error(
        msg("SLURM executor: prec_command '", config.prec_command, "' is not an absolute path"));
  if (config.suite_path.empty()) throw Error("SLURM executor: suite_path is empty");
  SlurmSubmission sub;
  for (const PlannedJob& j : plan.jobs)
    if (!jobFinished(j.paths.job_dir)) sub.jobs.push_back(&j);
  if (sub.jobs.empty()) return sub;

  if (fs::exists(arrayRecord(plan))) {
    const std::string previous =
        json::parse(pipeline::readText(arrayRecord(plan))).at("array_id").get<std::string>();
    if (!queuedTasks(previous).empty())
      throw Error(msg("SLURM array ", previous, " of ", plan.out_dir,
                      " is still queued or running (squeue --jobs ", previous,
                      "); wait for it to end or scancel ", previous, ", then run again"));
  }
  fs::create_directories(slurmDir(plan) / "logs");
  // A stale error.txt or progress.json would read as this run's outcome.
  for (const PlannedJob* j : sub.jobs) {
    fs::remove(errorFile(j->paths.job_dir));
    fs::remove(progressFile(j->paths.job_dir));
  }
  sub.script_path = (slurmDir(plan) / "suite.sbatch").string();
  pipeline::writeTextAtomically(sub.script_path, sbatchScript(plan, sub.jobs, config));
  fs::permissions(sub.script_path, fs::perms::owner_exec, fs::perm_options::add);

  const std::vector<std::string> cmd =
      sbatchCommand(plan, sub.script_path, sub.jobs.size(), config);
  const CommandResult r = runCommand(cmd);
  // --parsable prints "<id>" or "<id>;<cluster>".
  const std::string id = trim(r.output.substr(0, r.output.find(';')));
  if (r.status != 0 || id.empty() || !std::all_of(id.begin(), id.end(), ::isdigit))
    throw Error(msg("sbatch refused the array (status ", r.status, "): ", trim(r.output)));
  sub.array_id = id;

  json record = {{"array_id", id},
                 {"script", sub.script_path},
                 {"submitted", static_cast<long long>(std::time(nullptr))}};
  for (const std::string& a : cmd) record["sbatch"].push_back(a);
  for (const PlannedJob* j : sub.jobs) record["jobs"].push_back(j->id);
  pipeline::writeTextAtomically(arrayRecord(plan), record.dump(2) + "\n");
  return sub;
}

SuiteRunSummary waitForSlurmArray(const SuitePlan& plan, const SlurmSubmission& sub,
                                  const std::function<void(const SuiteProgress&)>& on_progress,
                                  const std::atomic<bool>* cancel) {
  SuiteRunSummary summary;
  summary.skipped = static_cast<int>(plan.jobs.size() - sub.jobs.size());
  if (sub.jobs.empty()) {
    if (on_progress) on_progress(SuiteProgress{});
    return summary;
  }
  using Clock = std::chrono::steady_clock;
  std::map<std::size_t, std::string> queued;
  for (std::size_t i = 0; i < sub.jobs.size(); ++i) queued[i] = "PENDING";
  auto next_squeue = Clock::now();
  Clock::time_point cancelled_at{};
  bool cancelled = false;
  int squeue_failures = 0;

  auto report = [&] {
    if (!on_progress) return;
    SuiteProgress p;
    p.total = static_cast<int>(sub.jobs.size());
    int pending = 0;
    for (std::size_t i = 0; i < sub.jobs.size(); ++i) {
      const PlannedJob& job = *sub.jobs[i];
      const double seconds = job.estimatedSeconds();
      p.total_seconds += seconds;
      if (jobFinished(job.paths.job_dir)) {
        ++p.finished;
        p.done_seconds += seconds;
      } else if (fs::exists(errorFile(job.paths.job_dir))) {
        ++p.failed;
        p.done_seconds += seconds;
      } else if (queued.count(i) && queued.at(i) == "RUNNING") {
        const JobProgress jp = readJobProgress(job.paths.job_dir);
        p.done_seconds += jp.fraction * seconds;
        p.note += (p.note.empty() ? "" : " | ") + job.inputs.job.method + " " + jp.stage;
      } else if (queued.count(i)) {
        ++pending;
      }
    }
    if (pending > 0) p.note = msg(pending, " queued", p.note.empty() ? "" : " | ", p.note);
    on_progress(p);
  };

  for (;;) {
    if (cancel && cancel->load() && !cancelled) {
      cancelled = true;
      cancelled_at = Clock::now();
      runCommand({"scancel", sub.array_id});
      next_squeue = Clock::now();
    }
    if (Clock::now() >= next_squeue) {
      try {
        queued = queuedTasks(sub.array_id);
        squeue_failures = 0;
      } catch (const Error&) {
        if (++squeue_failures > kSqueueFailuresAllowed) throw;
      }
      next_squeue = Clock::now() + (cancelled ? std::chrono::seconds(1) : kSqueuePeriod);
    }
    report();
    const bool all_settled = std::all_of(sub.jobs.begin(), sub.jobs.end(),
                                         [](const PlannedJob* j) { return settledOnDisk(*j); });
    if (queued.empty() || all_settled) break;
    if (cancelled && Clock::now() - cancelled_at > kCancelGrace) break;
    std::this_thread::sleep_for(kDiskPeriod);
  }

  for (std::size_t i = 0; i < sub.jobs.size(); ++i) {
    const PlannedJob& job = *sub.jobs[i];
    if (jobFinished(job.paths.job_dir)) {
      ++summary.finished;
    } else if (fs::exists(errorFile(job.paths.job_dir))) {
      ++summary.failed;
      summary.errors.push_back(failedJobLine(job, trim(jobError(job.paths.job_dir))));
    } else if (cancelled) {
      ++summary.cancelled;
    } else {
      ++summary.failed;
      summary.errors.push_back(failedJobLine(
          job, msg("its SLURM task ", sub.array_id, "_", i,
                   " ended without result.json or error.txt (killed, out of time or cancelled; "
                   "run again to resume): see ",
                   taskLog(plan, sub.array_id, i).string())));
    }
  }
  return summary;
}

SuiteRunSummary runSuiteOnSlurm(const SuitePlan& plan, const SlurmConfig& config,
                                const std::function<void(const SuiteProgress&)>& on_progress,
                                const std::atomic<bool>* cancel) {
  return waitForSlurmArray(plan, submitSuiteToSlurm(plan, config), on_progress, cancel);
}

const PlannedJob& plannedJobAt(const SuitePlan& plan, long long index) {
  if (index < 0 || index >= static_cast<long long>(plan.jobs.size()))
    throw Error(msg("--index ", index, " is not a job of the suite (it has ", plan.jobs.size(),
                    " jobs: 0..", plan.jobs.size() - 1, ")"));
  return plan.jobs[static_cast<std::size_t>(index)];
}

const PlannedJob& plannedJobWithId(const SuitePlan& plan, const std::string& id) {
  for (const PlannedJob& j : plan.jobs)
    if (j.id == id) return j;
  throw Error(msg("--id ", id, " is not a job of the suite",
                  " (the suite, its configs or the code changed since it was planned?)"));
}

JobRunStatus runJobAsTask(const PlannedJob& job,
                          const std::function<void(const JobProgress&)>& on_progress,
                          const std::atomic<bool>* cancel) {
  const int previous_blas = nn::setBlasThreads(1);
  auto last_write = std::chrono::steady_clock::now() - kProgressWritePeriod;
  const JobRunStatus status = runPlannedJob(
      job,
      [&](const JobProgress& p) {
        if (on_progress) on_progress(p);
        const auto now = std::chrono::steady_clock::now();
        if (now - last_write < kProgressWritePeriod) return;
        last_write = now;
        try {
          pipeline::writeTextAtomically(
              progressFile(job.paths.job_dir),
              json{{"stage", p.stage}, {"fraction", p.fraction}}.dump() + "\n");
        } catch (const std::exception&) {
          // Progress is a convenience for the submitting process; the job goes on without it.
        }
      },
      cancel);
  nn::setBlasThreads(previous_blas);
  return status;
}

JobProgress readJobProgress(const std::string& job_dir) {
  JobProgress p;
  try {
    const json j = json::parse(pipeline::readText(progressFile(job_dir)));
    p.stage = j.at("stage").get<std::string>();
    p.fraction = std::clamp(j.at("fraction").get<double>(), 0.0, 1.0);
  } catch (const std::exception&) {
    // Not written yet, or caught mid-rename: no progress to show.
  }
  return p;
}

}  // namespace prec::suite
