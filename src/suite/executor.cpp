#include "suite/executor.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "nn/blas.h"
#include "pipeline/run_dir.h"
#include "util/error.h"

namespace prec::suite {

namespace fs = std::filesystem;

namespace {
constexpr auto kProgressPeriod = std::chrono::milliseconds(250);

fs::path errorFile(const std::string& job_dir) {
  return fs::path(job_dir) / "error.txt";
}
}  // namespace

std::string describeJob(const WelfareJob& j) {
  return msg(j.method, " ", j.env, " ", j.dist, " seed ", j.seed, " noise ", j.noise, " labels ",
             j.labels_per_user, " steps ", j.iql_steps);
}

std::string jobError(const std::string& job_dir) {
  return fs::exists(errorFile(job_dir)) ? pipeline::readText(errorFile(job_dir)) : "";
}

JobRunStatus runPlannedJob(const PlannedJob& job,
                           const std::function<void(const JobProgress&)>& on_progress,
                           const std::atomic<bool>* cancel) {
  JobRunStatus status;
  try {
    fs::remove(errorFile(job.paths.job_dir));
    runJob(job.inputs, job.paths, job.estimate, on_progress, cancel);
  } catch (const Cancelled&) {
    status.kind = JobRunStatus::Kind::cancelled;
  } catch (const std::exception& e) {
    status.kind = JobRunStatus::Kind::failed;
    status.error = e.what();
    try {
      pipeline::writeTextAtomically(errorFile(job.paths.job_dir), status.error + "\n");
    } catch (const std::exception&) {
    }
  }
  return status;
}

std::string failedJobLine(const PlannedJob& job, const std::string& error) {
  return msg("job ", job.id, " (", describeJob(job.inputs.job), "): ", error);
}

SuiteRunSummary runSuiteLocally(const SuitePlan& plan, int workers,
                                const std::function<void(const SuiteProgress&)>& on_progress,
                                const std::atomic<bool>* cancel) {
  if (workers < 1) throw Error(msg("workers: ", workers, " is not >= 1"));
  SuiteRunSummary summary;
  std::vector<const PlannedJob*> queue;
  for (auto it = plan.jobs.rbegin(); it != plan.jobs.rend(); ++it) {
    if (jobFinished(it->paths.job_dir))
      ++summary.skipped;
    else
      queue.push_back(&*it);
  }
  SuiteProgress progress;
  progress.total = static_cast<int>(queue.size());
  for (const PlannedJob* j : queue) progress.total_seconds += j->estimatedSeconds();
  std::mutex mutex;
  std::vector<std::pair<const PlannedJob*, JobProgress>> running(static_cast<std::size_t>(workers));
  double finished_seconds = 0;

  auto worker = [&](std::size_t slot) {
    for (;;) {
      const PlannedJob* job;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (queue.empty() || (cancel && cancel->load())) return;
        job = queue.back();
        queue.pop_back();
        running[slot] = {job, JobProgress{}};
      }
      const JobRunStatus status = runPlannedJob(
          *job,
          [&](const JobProgress& p) {
            std::lock_guard<std::mutex> lock(mutex);
            running[slot].second = p;
          },
          cancel);
      std::lock_guard<std::mutex> lock(mutex);
      running[slot] = {nullptr, JobProgress{}};
      if (status.kind == JobRunStatus::Kind::cancelled) {
        ++summary.cancelled;
      } else if (status.kind == JobRunStatus::Kind::failed) {
        ++summary.failed;
        ++progress.failed;
        summary.errors.push_back(failedJobLine(*job, status.error));
      } else {
        ++summary.finished;
        ++progress.finished;
      }
      finished_seconds += job->estimatedSeconds();
    }
  };

  const int threads = std::max(1, std::min<int>(workers, static_cast<int>(queue.size())));
  const int previous_blas = nn::setBlasThreads(1);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker, std::size_t(t));
  auto report = [&] {
    if (!on_progress) return;
    SuiteProgress p;
    {
      std::lock_guard<std::mutex> lock(mutex);
      p = progress;
      p.done_seconds = finished_seconds;
      for (const auto& [job, jp] : running) {
        if (!job) continue;
        p.done_seconds += jp.fraction * job->estimatedSeconds();
        p.note += (p.note.empty() ? "" : " | ") + job->inputs.job.method + " " + jp.stage;
      }
    }
    on_progress(p);
  };
  for (;;) {
    bool idle;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const bool none_running = std::all_of(running.begin(), running.end(),
                                            [](const auto& r) { return r.first == nullptr; });
      const bool none_to_start = queue.empty() || (cancel && cancel->load());
      idle = none_running && none_to_start;
    }
    report();
    if (idle) break;
    std::this_thread::sleep_for(kProgressPeriod);
  }
  for (std::thread& t : pool) t.join();
  nn::setBlasThreads(previous_blas);
  report();
  return summary;
}

}  // namespace prec::suite
