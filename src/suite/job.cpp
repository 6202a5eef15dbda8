#include "suite/job.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <set>

#include <yaml-cpp/yaml.h>

#include "data/label_io.h"
#include "data/pool.h"
#include "deploy/gate.h"
#include "deploy/sha256.h"
#include "eval/welfare.h"
#include "learning/labelled_inputs.h"
#include "learning/reward_models/prec_ablations.h"
#include "learning/reward_models/reward_model.h"
#include "learning/reward_models/reward_models_config.h"
#include "learning/spr.h"
#include "nn/rng.h"
#include "pipeline/run_dir.h"
#include "pipeline/snapshot_selection.h"
#include "policy/iql.h"
#include "policy/policy.h"
#include "policy/relabel.h"
#include "users/scripted_users.h"
#include "util/config.h"
#include "util/error.h"
#include "world/rollouts.h"

namespace prec::suite {

namespace fs = std::filesystem;
using nlohmann::json;
using pipeline::readText;
using pipeline::writeAtomically;
using pipeline::writeTextAtomically;

namespace {

// Seed streams derived from the job's preference seed.
constexpr std::uint64_t kFitStream = 1;
constexpr std::uint64_t kIqlStream = 2;
constexpr std::uint64_t kEvalStream = 3;
// IQL steps between two looks at the cancel flag.
constexpr long kCancelSlice = 10;
// Transitions per encoder/reward pass when relabelling.
constexpr nn::Index kRelabelChunk = 4096;
const std::vector<std::string> kStages = {"labels", "spr", "fit", "iql", "welfare"};

// Where each stage's checkpoint lives in a job directory.
struct JobDir {
  fs::path root;
  fs::path inputs() const { return root / "job.json"; }
  fs::path config() const { return root / "config.yaml"; }
  fs::path descriptors() const { return root / "descriptors.yaml"; }
  fs::path users() const { return root / "users.yaml"; }
  fs::path labels() const { return root / "labels.h5"; }
  fs::path rewards(int r) const { return root / "fit" / ("rewards_" + std::to_string(r) + ".bin"); }
  fs::path fit() const { return root / "fit" / "fit.json"; }
  fs::path iqlCheckpoint(int r) const {
    return root / "iql" / ("reward_" + std::to_string(r) + ".ckpt");
  }
  fs::path policy(int r) const { return root / "iql" / ("policy_" + std::to_string(r) + ".bin"); }
  fs::path candidate(int r, long step) const {
    return root / "iql" / ("candidate_" + std::to_string(r) + "_" + std::to_string(step) + ".bin");
  }
  fs::path selection(int r) const {
    return root / "iql" / ("selection_" + std::to_string(r) + ".json");
  }
  fs::path phi(int r) const { return root / "welfare" / ("phi_" + std::to_string(r) + ".json"); }
  fs::path ledger() const { return root / "ledger.json"; }
  fs::path result() const { return root / "result.json"; }
};

// CPU seconds of the calling thread. A job runs on one thread with one BLAS thread, so this is
// the job's CPU time, whatever else shares the cores (wall time would count the waiting).
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double secondsSince(double t0) {
  return threadCpuSeconds() - t0;
}

void checkCancel(const std::atomic<bool>* cancel, const std::string& where) {
  if (cancel && cancel->load()) throw Cancelled(msg("job cancelled during ", where));
}

// Seconds and work per stage, summed over every process that worked on the job.
class Ledger {
 public:
  explicit Ledger(fs::path path) : path_(std::move(path)) {
    if (fs::exists(path_)) totals_ = json::parse(readText(path_));
    for (const char* k : {"seconds", "work"})
      if (!totals_.contains(k)) totals_[k] = json::object();
  }
  void add(const std::string& stage, double seconds, const std::string& work = "",
           double amount = 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    totals_["seconds"][stage] = totals_["seconds"].value(stage, 0.0) + seconds;
    if (!work.empty()) totals_["work"][work] = totals_["work"].value(work, 0.0) + amount;
    writeTextAtomically(path_, totals_.dump(1));
  }
  std::map<std::string, double> seconds() const { return totals_["seconds"]; }
  std::map<std::string, double> work() const { return totals_["work"]; }

 private:
  fs::path path_;
  std::mutex mutex_;
  json totals_ = json::object();
};

// An exclusive flock on a file, held for the object's life (released on any exit).
class FileLock {
 public:
  explicit FileLock(const fs::path& path) {
    fs::create_directories(path.parent_path());
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(msg("lock: cannot open ", path.string()));
    if (::flock(fd_, LOCK_EX) != 0) {
      ::close(fd_);
      throw Error(msg("lock: cannot lock ", path.string()));
    }
  }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

json jobJson(const WelfareJob& j) {
  return {{"method", j.method},      {"env", j.env},     {"dist", j.dist},
          {"seed", j.seed},          {"noise", j.noise}, {"labels_per_user", j.labels_per_user},
          {"iql_steps", j.iql_steps}};
}

WelfareJob jobFrom(const json& j) {
  WelfareJob w;
  w.method = j.at("method").get<std::string>();
  w.env = j.at("env").get<std::string>();
  w.dist = j.at("dist").get<std::string>();
  w.seed = j.at("seed").get<std::uint64_t>();
  w.noise = j.at("noise").get<int>();
  w.labels_per_user = j.at("labels_per_user").get<int>();
  w.iql_steps = j.at("iql_steps").get<long>();
  return w;
}

// Reports progress as the share of the job's weighted stages done.
class Progress {
 public:
  Progress(const StageWeights& weights, std::function<void(const JobProgress&)> sink)
      : sink_(std::move(sink)) {
    for (const std::string& s : kStages) {
      const auto it = weights.find(s);
      weights_[s] = it == weights.end() ? 1.0 : std::max(0.0, it->second);
      total_ += weights_[s];
    }
  }
  void report(const std::string& stage, double stage_fraction, const std::string& note = "") {
    if (!sink_) return;
    double done = 0;
    for (const std::string& s : kStages) {
      if (s == stage) break;
      done += weights_[s];
    }
    done += weights_[stage] * std::clamp(stage_fraction, 0.0, 1.0);
    sink_({stage, total_ > 0 ? done / total_ : 0.0, note});
  }

 private:
  std::function<void(const JobProgress&)> sink_;
  std::map<std::string, double> weights_;
  double total_ = 0;
};

// What one run of a job shares between its stages.
struct JobRun {
  const JobInputs& in;
  JobDir dir;
  fs::path cache_dir;
  Config config, descriptors, users;
  data::Pool pool;
  Ledger ledger;
  Progress progress;
  const std::atomic<bool>* cancel;
};

void labelsStage(JobRun& run) {
  if (fs::exists(run.dir.labels())) return;
  const double t0 = threadCpuSeconds();
  const WelfareJob& job = run.in.job;
  const users::UsersConfig ucfg =
      users::usersConfigFor(job.env, job.noise, run.descriptors, run.users, run.config);
  users::SampleConfig sc =
      users::sampleConfig(users::dataConfigFrom(run.config.section("data")), job.dist, job.seed);
  sc.labels_per_user = job.labels_per_user;
  sc.pool_path = run.in.pool_path;
  const users::SampledLabels s = users::sampleUsers(sc, run.pool, ucfg);
  writeAtomically(run.dir.labels(),
                  [&](const std::string& tmp) { data::saveLabels(tmp, s.labels, s.truth); });
  run.ledger.add("labels", secondsSince(t0), "labels", double(s.labels.size()));
}

// The encoder of the job's pool and spr: settings: from the shared cache, or trained into it
// (under a lock, so two jobs never train the same one).
learning::Encoder sprStage(JobRun& run) {
  const fs::path path = run.cache_dir / "spr" / (sprCacheKey(run.in) + ".bin");
  if (fs::exists(path)) return learning::Encoder::load(path.string());
  const FileLock lock(path.string() + ".lock");
  if (fs::exists(path)) return learning::Encoder::load(path.string());  // trained meanwhile
  const double t0 = threadCpuSeconds();
  const learning::SprConfig cfg = learning::sprConfigFrom(run.config.section("spr"));
  cfg.validate();
  learning::SprResult r =
      learning::trainSpr(learning::poolTransitions(run.pool), cfg, [&](int epoch, double loss) {
        checkCancel(run.cancel, "spr");
        run.progress.report("spr", double(epoch + 1) / cfg.epochs, msg("spr loss ", loss));
      });
  writeAtomically(path, [&](const std::string& tmp) { r.encoder.save(tmp); });
  run.ledger.add("spr", secondsSince(t0), "spr_epoch_transitions",
                 double(cfg.epochs) * double(run.pool.size()));
  return std::move(r.encoder);
}

struct FitOutcome {
  int num_rewards = 0;
  std::vector<int> reward_of_user;
  std::vector<int> trained;  // rewards serving a user, ascending
};

FitOutcome readFit(const JobDir& dir) {
  const json j = json::parse(readText(dir.fit()));
  return {j.at("num_rewards").get<int>(), j.at("reward_of_user").get<std::vector<int>>(),
          j.at("trained_rewards").get<std::vector<int>>()};
}

// The reward model on the labels alone (never ground truth), then every pool transition
// relabelled by each reward that serves a user.
FitOutcome fitStage(JobRun& run, learning::Encoder& encoder) {
  if (fs::exists(run.dir.fit())) return readFit(run.dir);
  checkCancel(run.cancel, "fit");
  run.progress.report("fit", 0, "fit " + run.in.job.method);
  const double t0 = threadCpuSeconds();
  const data::LabelSet labels = data::loadLabels(run.dir.labels().string());
  std::vector<std::int64_t> rows;
  const learning::LabelledSegments d =
      learning::labelledSegmentsFrom(labels, run.pool, encoder, &rows);
  const learning::RewardModelConfig rmc = learning::rewardModelConfigFrom(run.config);
  auto model = learning::makeRewardModel(run.in.job.method, rmc);
  const bool raw = model->input() == learning::RewardInput::kStateAction;
  const policy::LabelledSteps steps =
      raw ? policy::labelledSteps(run.pool, rows) : policy::LabelledSteps{};
  model->fit({&d, raw ? &steps.states : nullptr, raw ? &steps.actions : nullptr},
             nn::deriveSeed(run.in.job.seed, kFitStream));
  run.ledger.add("fit", secondsSince(t0), "fit_label_epochs",
                 double(d.numLabels()) * fitEpochs(run.in.job.method, rmc));
  checkCancel(run.cancel, "relabel");

  const double t1 = threadCpuSeconds();
  FitOutcome out;
  out.num_rewards = model->numRewards();
  std::set<int> served;
  for (int u = 0; u < model->numUsers(); ++u) {
    out.reward_of_user.push_back(model->rewardOfUser(u));
    served.insert(out.reward_of_user.back());
  }
  out.trained.assign(served.begin(), served.end());
  const learning::SprTransitions tr = learning::poolTransitions(run.pool);
  const policy::RelabelledRewards all = policy::relabelRewards(
      *model, &encoder, tr.states, tr.actions, kRelabelChunk, run.in.job.method);
  for (int r : out.trained) {
    const policy::RelabelledRewards one{all.source, {all.per_cluster[std::size_t(r)]}};
    writeAtomically(run.dir.rewards(r),
                    [&](const std::string& tmp) { policy::saveRelabelledRewards(one, tmp); });
  }
  writeTextAtomically(run.dir.fit(), json{{"num_rewards", out.num_rewards},
                                          {"reward_of_user", out.reward_of_user},
                                          {"trained_rewards", out.trained}}
                                         .dump(1));
  run.ledger.add("relabel", secondsSince(t1), "relabel_transitions",
                 double(run.pool.size()) * double(out.num_rewards));
  return out;
}

// Which candidate serves reward r, by the pipeline's snapshot selection (docs/iql.md) on the
// sim's falls alone: a reward model is not kept past the fit, so its learned reward cannot
// score the rollouts as `prec train` does, and every candidate scores 0 per step. The rule then
// keeps the latest candidate that fell no more often than the gate allows, or the one that fell
// least. Writes selection_<r>.json and returns the chosen candidate's step.
long selectCandidate(JobRun& run, int r, const std::vector<long>& steps,
                     const pipeline::SnapshotSelectionConfig& sel, double max_early_rate) {
  const double t0 = threadCpuSeconds();
  const pipeline::StepRewardFn no_reward = [](const Eigen::MatrixXf&, const Eigen::MatrixXf& a) {
    return Eigen::VectorXf::Zero(a.cols());
  };
  std::vector<pipeline::SnapshotScore> scores;
  double sim_steps = 0;
  for (long step : steps) {
    checkCancel(run.cancel, msg("snapshot selection of reward ", r));
    policy::Policy candidate = policy::Policy::load(run.dir.candidate(r, step).string());
    const auto episodes = pipeline::selectionEpisodes(run.in.job.env, candidate, sel);
    for (const world::RolloutEpisode& e : episodes) sim_steps += double(e.length());
    scores.push_back(pipeline::scoreEpisodes(step, episodes, no_reward));
  }
  const pipeline::SnapshotScore& chosen = scores[pipeline::chooseSnapshot(scores, max_early_rate)];
  json j{{"chosen_step", chosen.step},
         {"max_early_rate", max_early_rate},
         {"candidates", json::array()}};
  for (const pipeline::SnapshotScore& c : scores)
    j["candidates"].push_back(
        {{"step", c.step}, {"ended_early", c.ended_early}, {"episodes", c.episodes}});
  writeTextAtomically(run.dir.selection(r), j.dump(1) + "\n");
  run.ledger.add("select", secondsSince(t0), "selection_sim_steps", sim_steps);
  return chosen.step;
}

// One IQL policy per trained reward, resumed from its step checkpoint. With snapshot_selection
// on, the trainer's policy is kept at each candidate step, the final checkpoint is written
// before the candidates are scored (a resume re-scores them without retraining), and the chosen
// candidate becomes the reward's policy.
void iqlStage(JobRun& run, const FitOutcome& fit) {
  const policy::IqlConfig base = policy::iqlConfigFrom(run.config.section("iql"));
  base.validate();
  const pipeline::SnapshotSelectionConfig sel =
      pipeline::snapshotSelectionConfigFrom(run.config.section("snapshot_selection"));
  const double max_early_rate =
      deploy::gateConfigFrom(run.config.section("gate")).max_termination_rate;
  const long steps = base.steps;
  const long every = base.checkpoint_every > 0 ? base.checkpoint_every : steps;
  const std::vector<long> candidates =
      sel.enabled() ? pipeline::candidateSteps(steps, sel.every) : std::vector<long>{};
  const double total = double(steps) * double(fit.trained.size());
  double done = 0;
  for (int r : fit.trained) {
    if (fs::exists(run.dir.policy(r))) {
      done += double(steps);
      continue;
    }
    policy::IqlConfig cfg = base;
    cfg.seed =
        nn::deriveSeed(nn::deriveSeed(base.seed, nn::deriveSeed(run.in.job.seed, kIqlStream)),
                       static_cast<std::uint64_t>(r));
    const std::vector<float> rewards =
        policy::loadRelabelledRewards(run.dir.rewards(r).string(), run.pool.size())
            .per_cluster.at(0);
    policy::IqlTrainer trainer(policy::iqlDatasetFrom(run.pool, rewards), cfg);
    if (fs::exists(run.dir.iqlCheckpoint(r)))
      trainer.loadCheckpoint(run.dir.iqlCheckpoint(r).string());
    double t0 = threadCpuSeconds();
    long counted = trainer.stepsDone();  // steps whose seconds are in the ledger
    auto account = [&] {
      run.ledger.add("iql", secondsSince(t0), "iql_steps", double(trainer.stepsDone() - counted));
      counted = trainer.stepsDone();
      t0 = threadCpuSeconds();
    };
    auto save = [&] {
      writeAtomically(run.dir.iqlCheckpoint(r),
                      [&](const std::string& tmp) { trainer.saveCheckpoint(tmp); });
      account();
    };
    auto next_candidate = [&](long after) {
      for (long c : candidates)
        if (c > after) return c;
      return steps;
    };
    while (trainer.stepsDone() < steps) {
      if (run.cancel && run.cancel->load()) {
        save();
        checkCancel(run.cancel, msg("iql of reward ", r));
      }
      const long done_steps = trainer.stepsDone();
      const long to_boundary =
          std::min(every - done_steps % every, next_candidate(done_steps) - done_steps);
      trainer.runSteps(std::min({kCancelSlice, to_boundary, steps - done_steps}));
      const long step = trainer.stepsDone();
      run.progress.report("iql", (done + double(step)) / total,
                          msg("reward ", r, " step ", step, "/", steps));
      if (std::find(candidates.begin(), candidates.end(), step) != candidates.end())
        writeAtomically(run.dir.candidate(r, step),
                        [&](const std::string& tmp) { trainer.policy().save(tmp); });
      if (step % every == 0 && step < steps) save();
    }
    if (candidates.empty()) {
      writeAtomically(run.dir.policy(r),
                      [&](const std::string& tmp) { trainer.policy().save(tmp); });
      account();
    } else {
      save();  // the final step: a resume goes straight to the scoring
      const long chosen = selectCandidate(run, r, candidates, sel, max_early_rate);
      writeAtomically(run.dir.policy(r), [&](const std::string& tmp) {
        fs::copy_file(run.dir.candidate(r, chosen), tmp, fs::copy_options::overwrite_existing);
      });
      for (long c : candidates) fs::remove(run.dir.candidate(r, c));
    }
    fs::remove(run.dir.iqlCheckpoint(r));  // the policy supersedes it
    done += double(steps);
  }
}

struct PolicyPhi {
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();
  long steps = 0;
};

// E[phi] of every trained reward's policy (seeded rollouts, the same resets for every
// policy and method of a seed), each cached in welfare/.
std::map<int, PolicyPhi> welfareRollouts(JobRun& run, const FitOutcome& fit) {
  const eval::EvalConfig ec = eval::evalConfigFrom(run.config.section("eval"));
  const users::DescriptorConfig desc = users::descriptorConfig(
      users::descriptorsConfigFrom(run.descriptors.section("descriptors")), run.in.job.env);
  const std::uint64_t seed = nn::deriveSeed(run.in.job.seed, kEvalStream);
  std::map<int, PolicyPhi> out;
  int done = 0;
  for (int r : fit.trained) {
    if (!fs::exists(run.dir.phi(r))) {
      checkCancel(run.cancel, "welfare");
      const double t0 = threadCpuSeconds();
      policy::Policy p = policy::Policy::load(run.dir.policy(r).string());
      const std::vector<world::RolloutEpisode> eps = world::rolloutEpisodes(
          run.in.job.env, [&p](const float* obs, float* act) { p.act(obs, act); },
          ec.rollout_episodes, seed);
      const eval::ExpectedDescriptors e = eval::expectedDescriptors(eps, ec.segment_length, desc);
      long steps = 0;
      for (const world::RolloutEpisode& ep : eps) steps += ep.states.cols();
      writeTextAtomically(run.dir.phi(r), json{{"phi", {e.phi(0), e.phi(1), e.phi(2)}},
                                               {"slots", e.slots},
                                               {"described", e.described},
                                               {"steps", steps}}
                                              .dump(1));
      run.ledger.add("welfare", secondsSince(t0), "rollout_steps", double(steps));
    }
    const json j = json::parse(readText(run.dir.phi(r)));
    const std::vector<double> phi = j.at("phi").get<std::vector<double>>();
    out[r] = {Eigen::Vector3d(phi[0], phi[1], phi[2]), j.at("steps").get<long>()};
    run.progress.report("welfare", double(++done) / double(fit.trained.size()));
  }
  return out;
}

JobResult resultOf(JobRun& run, const FitOutcome& fit, const std::map<int, PolicyPhi>& phi) {
  const eval::EvalConfig ec = eval::evalConfigFrom(run.config.section("eval"));
  const data::LabelSet labels = data::loadLabels(run.dir.labels().string());
  const data::GroundTruth truth = data::loadGroundTruth(run.dir.labels().string());
  if (fit.reward_of_user.size() != labels.user_ids.size())
    throw Error(msg(run.dir.fit().string(), ": ", fit.reward_of_user.size(), " users, the labels ",
                    labels.user_ids.size()));
  std::vector<Eigen::Vector3d> phis;
  std::map<int, int> index;  // reward -> policy index
  for (const auto& [r, p] : phi) {
    index[r] = static_cast<int>(phis.size());
    phis.push_back(p.phi);
  }
  std::vector<int> policy_of_user;
  for (int r : fit.reward_of_user) policy_of_user.push_back(index.at(r));
  const Eigen::VectorXd u = eval::userUtilities(phis, policy_of_user, truth.w);
  const eval::Welfare w = eval::welfare(u, ec.egalitarian_fraction);
  JobResult out;
  out.id = jobId(run.in);
  out.job = run.in.job;
  out.code_version = run.in.code_version;
  out.num_rewards = fit.num_rewards;
  out.reward_of_user = fit.reward_of_user;
  out.trained_rewards = fit.trained;
  for (const auto& [r, p] : phi) out.phi[r] = {p.phi(0), p.phi(1), p.phi(2)};
  out.user_ids = labels.user_ids;
  out.utilities.assign(u.data(), u.data() + u.size());
  out.utilitarian = w.utilitarian;
  out.egalitarian = w.egalitarian;
  out.nash = w.nash;
  out.worst_off = w.worst_off;
  out.stage_seconds = run.ledger.seconds();
  out.work = run.ledger.work();
  return out;
}

// Writes the job's inputs into its directory (once), and refuses a directory that holds
// another job's.
void claimDir(const JobDir& dir, const JobInputs& in) {
  const json inputs = jobInputsJson(in);
  if (fs::exists(dir.inputs())) {
    if (json::parse(readText(dir.inputs())) != inputs)
      throw Error(msg("job directory ", dir.root.string(), " holds another job's inputs (",
                      dir.inputs().string(), ")"));
    return;
  }
  fs::create_directories(dir.root);
  writeTextAtomically(dir.config(), in.config_yaml + "\n");
  writeTextAtomically(dir.descriptors(), in.descriptors_yaml + "\n");
  writeTextAtomically(dir.users(), in.users_yaml + "\n");
  writeTextAtomically(dir.inputs(), inputs.dump(1));  // last: the directory is now this job's
}

}  // namespace

double fitEpochs(const std::string& method, const learning::RewardModelConfig& c) {
  const std::string base = method.substr(0, method.find('('));
  const learning::RewardModelsConfig& m = c.models;
  if (base == "Pooled") return m.pooled_epochs;
  if (base == "Indiv") return m.indiv_epochs;
  if (base == "RLDHP") return m.rldhp_epochs;
  if (base == "IdEmb") return m.idemb_epochs;
  if (base == "VPL") return m.vpl_epochs;
  if (base == "PREC" || learning::isPrecAblation(base)) {  // the ablations keep PREC's schedule
    const learning::LeakyEmConfig& em = c.clustering.em;
    return em.init_epochs + em.iterations * em.epochs_per_iteration;
  }
  throw Error(msg("fit cost: no epochs key known for reward model '", method, "'"));
}

json jobInputsJson(const JobInputs& in) {
  return {{"job", jobJson(in.job)},
          {"pool_path", in.pool_path},
          {"pool_sha256", in.pool_sha256},
          {"config_yaml", in.config_yaml},
          {"descriptors_yaml", in.descriptors_yaml},
          {"users_yaml", in.users_yaml},
          {"code_version", in.code_version}};
}

std::string jobId(const JobInputs& in) {
  json id = jobInputsJson(in);
  id.erase("pool_path");  // where the pool lies is not an input; its content is
  return deploy::sha256Hex(id.dump()).substr(0, 16);
}

std::string sprCacheKey(const JobInputs& in) {
  const Config c = Config::parse(in.config_yaml, "job config");
  const std::string spr = YAML::Dump(c.root().get<YAML::Node>("spr"));
  return deploy::sha256Hex(in.pool_sha256 + "\n" + spr + "\n" + in.code_version).substr(0, 16);
}

json jobResultJson(const JobResult& r) {
  json phi = json::object();
  for (const auto& [k, v] : r.phi) phi[std::to_string(k)] = v;
  return {{"id", r.id},
          {"job", jobJson(r.job)},
          {"code_version", r.code_version},
          {"num_rewards", r.num_rewards},
          {"reward_of_user", r.reward_of_user},
          {"trained_rewards", r.trained_rewards},
          {"phi", phi},
          {"user_ids", r.user_ids},
          {"utilities", r.utilities},
          {"welfare",
           {{"utilitarian", r.utilitarian},
            {"egalitarian", r.egalitarian},
            {"nash", r.nash},
            {"worst_off", r.worst_off}}},
          {"stage_seconds", r.stage_seconds},
          {"work", r.work}};
}

JobResult readJobResult(const std::string& path) {
  try {
    const json j = json::parse(readText(path));
    JobResult r;
    r.id = j.at("id").get<std::string>();
    r.job = jobFrom(j.at("job"));
    r.code_version = j.value("code_version", "");  // absent in older result files
    r.num_rewards = j.at("num_rewards").get<int>();
    r.reward_of_user = j.at("reward_of_user").get<std::vector<int>>();
    r.trained_rewards = j.at("trained_rewards").get<std::vector<int>>();
    for (const auto& [k, v] : j.at("phi").items())
      r.phi[std::stoi(k)] = v.get<std::vector<double>>();
    r.user_ids = j.at("user_ids").get<std::vector<std::string>>();
    r.utilities = j.at("utilities").get<std::vector<double>>();
    const json& w = j.at("welfare");
    r.utilitarian = w.at("utilitarian").get<double>();
    r.egalitarian = w.at("egalitarian").get<double>();
    r.nash = w.at("nash").get<double>();
    r.worst_off = w.at("worst_off").get<int>();
    r.stage_seconds = j.at("stage_seconds").get<std::map<std::string, double>>();
    r.work = j.at("work").get<std::map<std::string, double>>();
    return r;
  } catch (const json::exception& e) {
    throw Error(msg(path, ": not a finished job's result (", e.what(), "); delete it to redo"));
  }
}

std::string resultPath(const std::string& job_dir) {
  return JobDir{job_dir}.result().string();
}

bool jobFinished(const std::string& job_dir) {
  return fs::exists(resultPath(job_dir));
}

JobResult runJob(const JobInputs& in, const JobPaths& paths, const StageWeights& weights,
                 const std::function<void(const JobProgress&)>& on_progress,
                 const std::atomic<bool>* cancel) {
  const JobDir dir{paths.job_dir};
  if (fs::exists(dir.result())) return readJobResult(dir.result().string());
  if (in.job.labels_per_user < 1)
    throw Error(msg("labels_per_user: ", in.job.labels_per_user, " is not >= 1"));
  if (in.job.iql_steps < 1) throw Error(msg("iql_steps: ", in.job.iql_steps, " is not >= 1"));
  claimDir(dir, in);
  JobRun run{in,
             dir,
             paths.cache_dir,
             Config::load(dir.config().string()),
             Config::load(dir.descriptors().string()),
             Config::load(dir.users().string()),
             data::loadPool(in.pool_path),
             Ledger(dir.ledger()),
             Progress(weights, on_progress),
             cancel};
  if (run.pool.env != in.job.env)
    throw Error(
        msg("pool ", in.pool_path, ": holds env '", run.pool.env, "', not '", in.job.env, "'"));
  // The method's name (and argument) before any work.
  learning::makeRewardModel(in.job.method, learning::rewardModelConfigFrom(run.config));

  run.progress.report("labels", 0);
  labelsStage(run);
  run.progress.report("spr", 0);
  learning::Encoder encoder = sprStage(run);
  const FitOutcome fit = fitStage(run, encoder);
  run.progress.report("iql", 0);
  iqlStage(run, fit);
  const std::map<int, PolicyPhi> phi = welfareRollouts(run, fit);
  const JobResult result = resultOf(run, fit, phi);
  writeTextAtomically(dir.result(), jobResultJson(result).dump(1));
  run.progress.report("welfare", 1, "finished");
  return result;
}

}  // namespace prec::suite
