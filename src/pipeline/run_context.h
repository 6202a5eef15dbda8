#pragma once
// What the pipeline's stages share while one run executes: the request, the run directory, the
// typed configs, the labels and the pool, progress reporting and the per-stage wall clock.
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "data/label_io.h"
#include "data/pool.h"
#include "pipeline/run_dir.h"
#include "pipeline/stage_configs.h"
#include "pipeline/train.h"

namespace prec::pipeline {

double secondsSince(std::chrono::steady_clock::time_point t0);

// Progress over the whole run, with an ETA from this process's own pace.
class ProgressReporter {
 public:
  explicit ProgressReporter(std::function<void(const TrainProgress&)> sink)
      : sink_(std::move(sink)) {}
  void report(const std::string& stage, int cluster, double overall, double stage_progress,
              double objective, const std::string& message) {
    if (!sink_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    TrainProgress p;
    p.stage = stage;
    p.cluster = cluster;
    p.progress = std::clamp(overall, 0.0, 1.0);
    p.stage_progress = std::clamp(stage_progress, 0.0, 1.0);
    p.objective = objective;
    p.message = message;
    if (start_ < 0) start_ = p.progress;
    const double elapsed = secondsSince(t0_);
    if (p.progress > start_ + 1e-4 && elapsed > 1.0)
      p.eta_seconds = elapsed * (1.0 - p.progress) / (p.progress - start_);
    sink_(p);
  }

 private:
  std::function<void(const TrainProgress&)> sink_;
  std::mutex mutex_;
  double start_ = -1;  // the progress when this process started (a resumed run starts late)
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// Wall seconds per stage, summed over every process that worked on the run.
class StageTimer {
 public:
  explicit StageTimer(RunDir dir) : dir_(std::move(dir)) {
    if (std::filesystem::exists(dir_.timings()))
      totals_ = nlohmann::json::parse(readText(dir_.timings()));
  }
  void add(const std::string& stage, double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    totals_[stage] = totals_.value(stage, 0.0) + seconds;
    writeTextAtomically(dir_.timings(), totals_.dump(1));
  }
  std::vector<std::pair<std::string, double>> all() const {
    std::vector<std::pair<std::string, double>> out;
    for (auto it = totals_.begin(); it != totals_.end(); ++it)
      out.emplace_back(it.key(), it.value().get<double>());
    return out;
  }

 private:
  RunDir dir_;
  std::mutex mutex_;
  nlohmann::json totals_ = nlohmann::json::object();
};

// Throws prec::Cancelled when the run's cancel flag is set.
void checkCancel(const std::atomic<bool>* cancel, const std::string& where);

// What every stage shares.
struct Run {
  const TrainRequest& request;
  std::string run_id;
  RunDir dir;
  StageConfigs cfg;
  data::LabelSet labels;
  data::Pool pool;
  ProgressReporter& progress;
  StageTimer& timer;
  const std::atomic<bool>* cancel;
};

}  // namespace prec::pipeline
