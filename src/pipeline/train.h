#pragma once
// The whole learner as one call: SPR -> leaky EM -> relabel -> IQL per cluster -> validation
// gate -> signed bundle. Each stage writes a checkpoint into the run directory, so a run that
// was stopped (cancelled, killed) resumes from the last finished stage, and IQL from its last
// step checkpoint. The `prec train` command and the learner node are thin shells around it.
// Learning reads labels only (a LabelSet or the collector's store), never ground truth.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace prec::pipeline {

// What to train. Paths are taken as given (the caller resolves defaults).
struct TrainRequest {
  std::string run_dir;      // runs/<id>: checkpoints, the bundle, logs
  std::string run_id;       // "" = the run directory's name
  std::string config_path;  // config/paper.yaml, quick.yaml, ...
  std::string config_yaml;  // inline overrides on top ("" = none)
  std::string env;          // hopper | walker2d | halfcheetah | ant
  int k = 0;                // clusters = policies
  std::string pool_path;    // the pool HDF5 the labels' segments index
  std::string labels_path;  // an HDF5 label file, or ...
  std::string labels_db;    // ... the collector's SQLite store (read-only; WAL)
  bool resume = false;      // false: refuse a run directory that already holds a run
};

// Progress over the whole run, as the actionlib feedback and the progress bars show it.
struct TrainProgress {
  std::string stage;    // spr | em | relabel | iql | validate | bundle
  int cluster = -1;     // the IQL cluster, or -1
  double progress = 0;  // [0, 1] over the whole run
  double stage_progress = 0;
  double objective = 0;     // SPR loss, leaky ELBO or the IQL losses' sum
  double eta_seconds = -1;  // -1 while unknown
  std::string message;
};

struct ClusterOutcome {
  int cluster = 0;
  std::vector<std::string> users;
  bool empty = false;
  bool validated = false;
  bool withheld = false;     // failed the gate, so the bundle carries no policy for it
  std::string failed_check;  // "" when validated
};

struct TrainResult {
  std::string run_id;
  std::string bundle_dir;  // "" when no bundle was written
  // The bundle serves at least one cluster and every served policy passed the gate (a cluster
  // that failed is withheld under deploy.failed_clusters: withhold).
  bool validated = false;
  std::string verdict;  // one line for people
  std::vector<ClusterOutcome> clusters;
  std::vector<std::string> user_ids;  // the assignment table: user_ids[i] -> assignment[i]
  std::vector<int> assignment;
  std::vector<double> responsibilities;  // N x K row-major
  std::vector<std::pair<std::string, double>> stage_seconds;
};

// Throws prec::Error naming the field and value for a bad request (k < 1, k above the number of
// users with labels, an unknown env, a missing pool, label file or store, an unreadable config),
// before any work starts. Cheap: the node calls it to reject a goal.
void checkRequest(const TrainRequest& request);

// The request stored in a run directory (for `prec train --resume DIR`); resume is false.
TrainRequest storedRequest(const std::string& run_dir);

// Runs (or resumes) the pipeline. `cancel`, when set, stops the run at the next step boundary
// with prec::Cancelled; the checkpoints written so far stay valid for a resume.
TrainResult train(const TrainRequest& request,
                  const std::function<void(const TrainProgress&)>& on_progress = {},
                  const std::atomic<bool>* cancel = nullptr);

}  // namespace prec::pipeline
