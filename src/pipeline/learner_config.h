#pragma once
// The learner node's private parameters (config/learner.yaml documents every key) and how a
// Learn goal becomes a TrainRequest: empty goal fields fall back to these defaults, and the run
// id names the run directory, so a goal with an existing run's id resumes it. The node turns its
// parameter namespace into a Config and reads it here.
#include <string>

#include "pipeline/train.h"
#include "util/config.h"

namespace prec::pipeline {

struct LearnerConfig {
  std::string runs_dir;           // run directories are <runs_dir>/<run_id>
  std::string config;             // run config when a goal gives none
  std::string config_yaml;        // inline overrides when a goal gives none ("" = none)
  std::string pool;               // trajectory pool when a goal gives none
  std::string labels_db;          // the collector's store when a goal gives none
  double feedback_rate = 0;       // Hz: most feedback messages per second
  double diagnostics_period = 0;  // s
};
// Every key is required; throws prec::Error naming the key when one is missing or out of range.
LearnerConfig learnerConfigFrom(const ConfigSection& section);

// The fields of a Learn goal, as the node receives them ("" = the node's default).
struct LearnGoal {
  int k = 0;
  std::string env;
  std::string config_path;
  std::string config_yaml;
  std::string run_id;
  std::string pool_path;
  std::string labels_db;
};

// The request for `goal`: defaults filled from `config`, run_dir = runs_dir/run_id, where an
// empty run id becomes `new_run_id`. resume is set when that directory already holds a run.
// Throws prec::Error naming the field for a run id that is not a plain name (letters, digits,
// '.', '_', '-', not starting with '.').
TrainRequest learnRequest(const LearnerConfig& config, const LearnGoal& goal,
                          const std::string& new_run_id);

}  // namespace prec::pipeline
