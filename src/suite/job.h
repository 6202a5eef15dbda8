#pragma once
// One welfare job: a reward model of the welfare comparison on one env, preference
// distribution, seed, noise level, label budget and IQL step count, from scripted users'
// labels to what each user gets. Stages, each checkpointed in the job's directory so a job
// stopped at any point (cancelled, killed) resumes where it stopped:
//   labels   the scripted users' labels and their ground truth (labels.h5)
//   spr      the frozen SPR encoder, shared by every job on the same pool and spr: settings
//            (cache/spr/<key>.bin, trained once under a file lock)
//   fit      the reward model fitted on the labels, and the pool relabelled by each of its
//            rewards that serves a user (fit/); the model itself is not stored, so a job
//            stopped while fitting refits (seeded, so to the same rewards)
//   iql      one IQL policy per served reward, from the trainer's step checkpoints (iql/)
//   welfare  per policy E[phi] of seeded rollouts (welfare/), u_i = w_i . E[phi] of the
//            policy serving user i, and the utilitarian, egalitarian and Nash welfare
// then result.json, which marks the job finished. Ground truth is read by the welfare stage
// only; the reward model sees the labels alone.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "learning/reward_models/reward_models_config.h"

namespace prec::suite {

// What varies between the jobs of a suite.
struct WelfareJob {
  std::string method;  // reward-model registry name: Pooled, PREC(3), ...
  std::string env;
  std::string dist;
  std::uint64_t seed = 0;  // preference seed: users, fit, IQL and eval streams derive from it
  int noise = 0;
  int labels_per_user = 0;
  long iql_steps = 0;
};

// Everything a job's outcome depends on; its id is the hash of all of it.
struct JobInputs {
  WelfareJob job;
  std::string pool_path;
  std::string pool_sha256;
  std::string config_yaml;  // the effective run config (iql.steps and data.labels_per_user set)
  std::string descriptors_yaml;
  std::string users_yaml;
  std::string code_version;
};
nlohmann::json jobInputsJson(const JobInputs& in);
// 16 hex characters of the SHA-256 of jobInputsJson: the job's directory name.
std::string jobId(const JobInputs& in);
// The SPR cache key of a job: its pool, the spr: section of its run config and the code.
std::string sprCacheKey(const JobInputs& in);

// The job's outcome (result.json).
struct JobResult {
  std::string id;
  WelfareJob job;
  std::string code_version;  // of the build that ran it ("" in results written before it was kept)
  int num_rewards = 0;
  std::vector<int> reward_of_user;         // per user of the label file
  std::vector<int> trained_rewards;        // rewards serving at least one user (one policy each)
  std::map<int, std::vector<double>> phi;  // E[phi] per trained reward
  std::vector<std::string> user_ids;
  std::vector<double> utilities;
  double utilitarian = 0, egalitarian = 0, nash = 0;
  int worst_off = 0;
  // CPU seconds per stage summed over every process that worked on the job, and the work
  // they did (for stage_costs:): labels, spr_epochs x transitions (0 when the encoder came
  // from the cache), label-epochs of the fit, transitions x rewards relabelled, IQL steps,
  // rollout env steps.
  std::map<std::string, double> stage_seconds;
  std::map<std::string, double> work;
};
nlohmann::json jobResultJson(const JobResult& r);
// Throws prec::Error naming the file when it is not a finished job's result.
JobResult readJobResult(const std::string& path);

// Progress of one job: the stage and the share of the job done, weighted by `weights`.
struct JobProgress {
  std::string stage;
  double fraction = 0;
  std::string note;
};
// Estimated seconds per stage (labels, spr, fit, iql, welfare): the progress weights.
using StageWeights = std::map<std::string, double>;

struct JobPaths {
  std::string job_dir;    // <out>/jobs/<id>
  std::string cache_dir;  // <out>/cache (the shared SPR encoders)
};

// Runs (or resumes) the job; returns its result (read back when it had finished). `cancel`,
// when set, stops it at the next step boundary with prec::Cancelled, its checkpoints valid.
// Throws prec::Error naming the field for bad inputs (an unknown method, a pool of another
// env, a budget larger than the pool's segments).
JobResult runJob(const JobInputs& in, const JobPaths& paths, const StageWeights& weights = {},
                 const std::function<void(const JobProgress&)>& on_progress = {},
                 const std::atomic<bool>* cancel = nullptr);

// The label-epochs a method's fit runs per label (the unit of stage_costs' fit figure): its
// epochs key (PREC: em.init_epochs + em.iterations x em.epochs_per_iteration).
double fitEpochs(const std::string& method, const learning::RewardModelConfig& config);

// The result file of a job directory, and whether the job finished.
std::string resultPath(const std::string& job_dir);
bool jobFinished(const std::string& job_dir);

}  // namespace prec::suite
