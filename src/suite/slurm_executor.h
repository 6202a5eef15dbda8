#pragma once
// The SLURM executor: a suite's unfinished jobs as one SLURM job array, one array task per
// job, each task a `prec suite run-job` process on one CPU (OpenBLAS at one thread). The
// tasks write what the local executor writes (the job's checkpoints, result.json or
// error.txt) plus progress.json, so the submitting process shows the same progress bar and
// returns the same summary by reading the job directories while it polls squeue. The job
// directories must be on a file system every node sees, and `prec` at the same path there.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "suite/executor.h"
#include "suite/plan.h"

namespace prec::suite {

struct SlurmConfig {
  std::string suite_path;                // the suite file the tasks plan again (the plan's source)
  std::string prec_command;              // the `prec` executable the tasks run (an absolute path)
  std::string partition;                 // "" = the cluster's default partition
  std::vector<std::string> sbatch_args;  // more sbatch options, passed as they are
};

// One submitted array: task i runs jobs[i].
struct SlurmSubmission {
  std::string array_id;
  std::string script_path;
  std::vector<const PlannedJob*> jobs;
};

// The batch script of an array over `jobs` (task i runs jobs[i] by id).
std::string sbatchScript(const SuitePlan& plan, const std::vector<const PlannedJob*>& jobs,
                         const SlurmConfig& config);
// The sbatch command line that submits `script_path` as an array of `tasks` tasks.
std::vector<std::string> sbatchCommand(const SuitePlan& plan, const std::string& script_path,
                                       std::size_t tasks, const SlurmConfig& config);

// Writes <out>/slurm/suite.sbatch and submits one array over the unfinished jobs (none when
// every job finished: array_id stays ""). Throws prec::Error naming the tool when sbatch or
// squeue is not on PATH, quoting sbatch when it refuses, and when an array this suite
// submitted earlier is still queued or running (its tasks would run the same jobs twice).
SlurmSubmission submitSuiteToSlurm(const SuitePlan& plan, const SlurmConfig& config);

// Polls until every task of the array has left the queue (or every job has its result.json
// or error.txt), reporting progress like runSuiteLocally; on `cancel` it scancels the array
// and waits for the tasks to stop at a checkpoint. A job that ended with neither file (a
// task killed, out of time, cancelled from outside) counts as failed, naming its log.
SuiteRunSummary waitForSlurmArray(const SuitePlan& plan, const SlurmSubmission& submission,
                                  const std::function<void(const SuiteProgress&)>& on_progress = {},
                                  const std::atomic<bool>* cancel = nullptr);

// submitSuiteToSlurm, then waitForSlurmArray.
SuiteRunSummary runSuiteOnSlurm(const SuitePlan& plan, const SlurmConfig& config,
                                const std::function<void(const SuiteProgress&)>& on_progress = {},
                                const std::atomic<bool>* cancel = nullptr);

// --- the task side (`prec suite run-job`) ---

// The job at `index` of the plan's expansion order, or with id `id`; prec::Error naming the
// value otherwise.
const PlannedJob& plannedJobAt(const SuitePlan& plan, long long index);
const PlannedJob& plannedJobWithId(const SuitePlan& plan, const std::string& id);

// Runs (or resumes) one job in this process as an array task does: one BLAS thread,
// progress.json in its directory every few seconds, error.txt on failure.
JobRunStatus runJobAsTask(const PlannedJob& job,
                          const std::function<void(const JobProgress&)>& on_progress = {},
                          const std::atomic<bool>* cancel = nullptr);

// The progress a task last wrote for the job (stage "" and fraction 0 when none).
JobProgress readJobProgress(const std::string& job_dir);

}  // namespace prec::suite
