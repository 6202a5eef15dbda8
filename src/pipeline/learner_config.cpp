#include "pipeline/learner_config.h"

#include <filesystem>

#include "pipeline/run_dir.h"

namespace prec::pipeline {

namespace {

// A run id is a directory name under runs_dir: nothing that could climb out of it.
bool isPlainRunId(const std::string& id) {
  if (id.empty() || id.front() == '.') return false;
  for (const char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

std::string orDefault(const std::string& value, const std::string& fallback) {
  return value.empty() ? fallback : value;
}

}  // namespace

LearnerConfig learnerConfigFrom(const ConfigSection& section) {
  LearnerConfig c;
  c.runs_dir = section.get<std::string>("runs_dir");
  c.config = section.get<std::string>("config");
  c.config_yaml = section.get<std::string>("config_yaml");
  c.pool = section.get<std::string>("pool");
  c.labels_db = section.get<std::string>("labels_db");
  c.feedback_rate = section.get<double>("feedback_rate");
  c.diagnostics_period = section.get<double>("diagnostics_period");
  section.rejectUnknown();
  if (c.runs_dir.empty()) section.fail("runs_dir", "is empty");
  if (!(c.feedback_rate > 0)) section.fail("feedback_rate", "is not > 0");
  if (!(c.diagnostics_period > 0)) section.fail("diagnostics_period", "is not > 0");
  return c;
}

TrainRequest learnRequest(const LearnerConfig& config, const LearnGoal& goal,
                          const std::string& new_run_id) {
  const std::string run_id = orDefault(goal.run_id, new_run_id);
  if (!isPlainRunId(run_id))
    throw Error(
        msg("run_id: '", run_id,
            "' is not a plain name (letters, digits, '.', '_', '-'; not starting with '.')"));
  TrainRequest r;
  r.run_id = run_id;
  r.run_dir = (std::filesystem::path(config.runs_dir) / run_id).string();
  r.env = goal.env;
  r.k = goal.k;
  r.config_path = orDefault(goal.config_path, config.config);
  r.config_yaml = orDefault(goal.config_yaml, config.config_yaml);
  r.pool_path = orDefault(goal.pool_path, config.pool);
  r.labels_db = orDefault(goal.labels_db, config.labels_db);
  r.resume = std::filesystem::exists(RunDir(r.run_dir).request());
  return r;
}

}  // namespace prec::pipeline
