#pragma once
// The local executor: a suite's unfinished jobs on `workers` threads at once (each job alone on
// its thread, OpenBLAS at one thread, so two jobs keep two cores busy without two thread pools
// fighting). A job that fails leaves error.txt in its directory and the others go on; a cancel
// stops every running job at its next step boundary, checkpoints kept.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "suite/plan.h"

namespace prec::suite {

struct SuiteProgress {
  int total = 0;     // unfinished jobs when the run started
  int finished = 0;  // of those, finished since
  int failed = 0;
  double done_seconds = 0;   // estimated seconds of the work done (finished + running shares)
  double total_seconds = 0;  // estimated seconds of every job this run runs
  std::string note;          // the running jobs' stages
};

struct SuiteRunSummary {
  int skipped = 0;  // finished before the run
  int finished = 0;
  int failed = 0;
  int cancelled = 0;
  std::vector<std::string> errors;  // "job <id> (<method> ...): <what>"
};

// How one run of a planned job ended; `error` is what error.txt holds when it failed.
struct JobRunStatus {
  enum class Kind { finished, failed, cancelled };
  Kind kind = Kind::finished;
  std::string error;
};

// Runs (or resumes) one planned job in the calling thread: clears the error.txt a previous
// run left, runs the job, and on failure writes error.txt in its directory. Never throws for
// a failing job; a cancel (prec::Cancelled) is returned as `cancelled`. Both executors run
// their jobs through this.
JobRunStatus runPlannedJob(const PlannedJob& job,
                           const std::function<void(const JobProgress&)>& on_progress = {},
                           const std::atomic<bool>* cancel = nullptr);

// The summary line of a failed job: "job <id> (<describeJob>): <error>".
std::string failedJobLine(const PlannedJob& job, const std::string& error);

// A one-line description of a job's parameters: "PREC(3) hopper three_groups seed 0 noise 0
// labels 50 steps 100000".
std::string describeJob(const WelfareJob& job);

SuiteRunSummary runSuiteLocally(const SuitePlan& plan, int workers,
                                const std::function<void(const SuiteProgress&)>& on_progress = {},
                                const std::atomic<bool>* cancel = nullptr);

// The error a failed job left in its directory ("" when none).
std::string jobError(const std::string& job_dir);

}  // namespace prec::suite
