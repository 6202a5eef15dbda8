#include "pipeline/train.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <mutex>

#include <nlohmann/json.hpp>

#include "data/label_export.h"
#include "data/label_io.h"
#include "data/label_store.h"
#include "data/pool.h"
#include "learning/heldout.h"
#include "learning/labelled_inputs.h"
#include "learning/prec_fit.h"
#include "nn/blas.h"
#include "pipeline/deploy_stages.h"
#include "pipeline/em_checkpoint.h"
#include "pipeline/run_context.h"
#include "pipeline/run_dir.h"
#include "pipeline/snapshot_selection.h"
#include "pipeline/stage_configs.h"
#include "policy/iql.h"
#include "policy/relabel.h"
#include "util/config.h"
#include "util/error.h"
#include "util/parallel_for.h"
#include "world/env.h"

namespace prec::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Share of the whole run each stage takes, for one progress figure over the run. IQL
// dominates (K x steps gradient steps).
constexpr double kSprShare = 0.04, kEmShare = 0.03, kRelabelShare = 0.01, kIqlShare = 0.90;
// Seed stream of the held-out label split (derived from em.seed).
constexpr std::uint64_t kHeldOutStream = 11;
// IQL steps between two looks at the cancel flag, and between two progress reports.
constexpr long kCancelSlice = 100, kReportEvery = 100;
// Transitions per encoder/heads pass when relabelling.
constexpr nn::Index kRelabelChunk = 4096;

// The run's config: the snapshot in its directory once it has one (a resumed run trains with
// the settings it started with, whatever config_path holds now), else config_path with the
// request's overrides.
Config effectiveConfig(const TrainRequest& r) {
  const RunDir dir(r.run_dir);
  if (r.resume && fs::exists(dir.config())) return Config::load(dir.config().string());
  Config c = Config::load(r.config_path);
  if (!r.config_yaml.empty()) c.overlay(Config::parse(r.config_yaml, "config_yaml"));
  return c;
}

data::LabelSet requestLabels(const TrainRequest& r) {
  if (!r.labels_db.empty()) {
    const data::LabelStore store(r.labels_db, data::LabelStore::Open::kReadOnly);
    data::LabelSet set = data::labelSetFromStore(store);
    set.meta.env = r.env;
    return set;
  }
  return data::loadLabels(r.labels_path);
}

int usersWithLabels(const data::LabelSet& labels) {
  std::vector<char> seen(labels.user_ids.size(), 0);
  for (std::size_t m = 0; m < labels.size(); ++m) seen[labels.user[m]] = 1;
  return static_cast<int>(std::count(seen.begin(), seen.end(), 1));
}

json requestJson(const TrainRequest& r, const std::string& run_id) {
  return {{"run_id", run_id},
          {"env", r.env},
          {"k", r.k},
          {"config_path", r.config_path},
          {"config_yaml", r.config_yaml},
          {"pool_path", r.pool_path},
          {"labels_path", r.labels_path},
          {"labels_db", r.labels_db}};
}

// A resumed run must be the same run: same env, K, config and pool.
void checkSameRun(const RunDir& dir, const TrainRequest& r, const std::string& run_id) {
  const json stored = json::parse(readText(dir.request()));
  const json now = requestJson(r, run_id);
  for (const char* key : {"env", "k", "config_path", "config_yaml", "pool_path"})
    if (stored.at(key) != now.at(key))
      throw Error(msg("run_dir ", dir.root().string(), ": ", key, " ", now.at(key).dump(),
                      " differs from the stored run's ", stored.at(key).dump(),
                      " (resume with the same request, or use another run id)"));
}

// Stage 1: SPR on every pool transition; the frozen encoder is the checkpoint.
learning::Encoder sprStage(Run& run) {
  if (fs::exists(run.dir.encoder())) return learning::Encoder::load(run.dir.encoder().string());
  const auto t0 = std::chrono::steady_clock::now();
  learning::SprTrainer trainer(learning::poolTransitions(run.pool), run.cfg.spr);
  const int epochs = run.cfg.spr.epochs;
  json losses = json::array();
  for (int e = 0; e < epochs; ++e) {
    checkCancel(run.cancel, "spr");
    const double loss = trainer.runEpoch();
    losses.push_back(loss);
    const double f = double(e + 1) / epochs;
    run.progress.report("spr", -1, kSprShare * f, f, loss, msg("epoch ", e + 1, "/", epochs));
  }
  learning::Encoder encoder = trainer.encoder();
  writeTextAtomically(run.dir.sprLog(), json{{"loss", losses}}.dump(1));
  writeAtomically(run.dir.encoder(), [&](const std::string& tmp) { encoder.save(tmp); });
  run.timer.add("spr", secondsSince(t0));
  return encoder;
}

// Stage 2: leaky EM on the training share of the labels; heads + assignment are the checkpoint.
EmCheckpoint emStage(Run& run, learning::Encoder& encoder, const data::LabelSet& train_labels,
                     learning::RewardHeads& heads) {
  const int k = run.request.k;
  const learning::ClusteringConfig& cc = run.cfg.clustering;
  learning::RewardHeadConfig head_config = cc.reward_heads;
  // The heads' members train side by side on the process's BLAS threads, one BLAS thread each.
  head_config.workers = nn::blasThreads();
  if (hasEmCheckpoint(run.dir, k)) {
    heads = learning::RewardHeads(head_config, encoder.latentDim(), k, 0);
    return loadEmCheckpoint(run.dir, heads);
  }
  const auto t0 = std::chrono::steady_clock::now();
  checkCancel(run.cancel, "em");
  const learning::LabelledSegments data =
      learning::labelledSegmentsFrom(train_labels, run.pool, encoder);
  const int rounds = 2 + cc.em.iterations * 2;  // records: init-z, init-M, (E, M) x it, final-E
  int done = 0;
  auto init = learning::makeClusteringMethod(cc.em.init, cc);
  learning::PrecFit fit = learning::fitPrec(
      data, k, cc.em.seed, head_config, cc.em, *init, [&](const learning::ElboRecord& rec) {
        const double f = std::min(1.0, double(++done) / (rounds + 1));
        run.progress.report(
            "em", -1, kSprShare + kEmShare * f, f, rec.elbo,
            msg(rec.phase, " iteration ", rec.iteration, ", ", rec.non_empty, " clusters used"));
      });
  heads = std::move(fit.heads);
  EmCheckpoint em{train_labels.user_ids, std::move(fit.em)};
  saveEmCheckpoint(run.dir, heads, em);
  run.timer.add("em", secondsSince(t0));
  return em;
}

// Stage 3: every pool transition relabelled by every cluster's reward (cached per cluster).
std::vector<std::vector<float>> relabelStage(Run& run, learning::Encoder& encoder,
                                             learning::RewardHeads& heads) {
  const int k = run.request.k;
  bool cached = true;
  for (int c = 0; c < k; ++c) cached = cached && fs::exists(run.dir.rewards(c));
  std::vector<std::vector<float>> out(k);
  if (cached) {
    for (int c = 0; c < k; ++c)
      out[c] = policy::loadRelabelledRewards(run.dir.rewards(c).string(), run.pool.size())
                   .per_cluster.at(0);
    return out;
  }
  const auto t0 = std::chrono::steady_clock::now();
  checkCancel(run.cancel, "relabel");
  const learning::SprTransitions tr = learning::poolTransitions(run.pool);
  policy::RelabelledRewards all = policy::relabelRewards(
      encoder, heads, tr.states, tr.actions, kRelabelChunk, run.dir.emResult().string());
  for (int c = 0; c < k; ++c) {
    policy::RelabelledRewards one{all.source, {all.per_cluster[c]}};
    writeAtomically(run.dir.rewards(c),
                    [&](const std::string& tmp) { policy::saveRelabelledRewards(one, tmp); });
    out[c] = std::move(all.per_cluster[c]);
  }
  run.progress.report("relabel", -1, kSprShare + kEmShare + kRelabelShare, 1, 0,
                      msg(k, " clusters x ", run.pool.size(), " transitions"));
  run.timer.add("relabel", secondsSince(t0));
  return out;
}

// Stage 4: one IQL policy per cluster, checkpointed every iql.checkpoint_every steps. The
// clusters are spread over `workers` threads, each with one BLAS thread, so K policies keep
// the cores busy without two thread pools fighting. Each cluster's run is deterministic
// whatever the scheduling: its own seed, its own networks.
void iqlStage(Run& run, const std::vector<std::vector<float>>& rewards,
              const std::vector<int>& clusters, int workers) {
  const long steps = run.cfg.iql.steps;
  const long every = run.cfg.iql.checkpoint_every > 0 ? run.cfg.iql.checkpoint_every : steps;
  const SnapshotSelectionConfig& selection = run.cfg.snapshot_selection;
  const long select_every = selection.enabled() ? selection.every : steps;
  const double base = kSprShare + kEmShare + kRelabelShare;
  std::vector<long> done(rewards.size(), 0);
  std::mutex done_mutex;
  auto overall = [&] {
    long sum = 0;
    for (int c : clusters) sum += done[c];
    return base +
           kIqlShare * double(sum) / double(steps * std::max<std::size_t>(1, clusters.size()));
  };
  // Done: the policy, or under snapshot selection the last step's candidate.
  auto trained = [&](int c) {
    return fs::exists(selection.enabled() ? run.dir.snapshot(c, steps) : run.dir.policy(c));
  };
  auto train_cluster = [&](int c) {
    if (trained(c)) {
      std::lock_guard<std::mutex> lock(done_mutex);
      done[c] = steps;
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    policy::IqlConfig cfg = run.cfg.iql;
    cfg.seed = nn::deriveSeed(run.cfg.iql.seed, static_cast<std::uint64_t>(c));
    policy::IqlTrainer trainer(policy::iqlDatasetFrom(run.pool, rewards[c]), cfg);
    if (fs::exists(run.dir.iqlCheckpoint(c)))
      trainer.loadCheckpoint(run.dir.iqlCheckpoint(c).string());
    auto save = [&] {
      writeAtomically(run.dir.iqlCheckpoint(c),
                      [&](const std::string& tmp) { trainer.saveCheckpoint(tmp); });
    };
    // Steps run in short slices so a cancel is seen within kCancelSlice steps; the trainer's
    // state after any step resumes bit for bit, so a cancel checkpoints where it stopped.
    while (trainer.stepsDone() < steps) {
      if (run.cancel && run.cancel->load()) {
        save();
        checkCancel(run.cancel, msg("iql of cluster ", c));
      }
      const long to_boundary = every - trainer.stepsDone() % every;
      const long to_selection = select_every - trainer.stepsDone() % select_every;
      const long slice =
          std::min({kCancelSlice, to_boundary, to_selection, steps - trainer.stepsDone()});
      trainer.runSteps(slice);
      const long step = trainer.stepsDone();
      if (step % kReportEvery == 0 || step == steps) {
        const policy::IqlLosses& l = trainer.lastLosses();
        double f;
        {
          std::lock_guard<std::mutex> lock(done_mutex);
          done[c] = step;
          f = overall();
        }
        run.progress.report("iql", c, f, double(step) / steps, l.value + l.q + l.actor,
                            msg("cluster ", c, " step ", step, "/", steps, "  V ", l.value, "  Q ",
                                l.q, "  actor ", l.actor));
      }
      if (selection.enabled() && (step % select_every == 0 || step == steps))
        writeAtomically(run.dir.snapshot(c, step),
                        [&](const std::string& tmp) { trainer.policy().save(tmp); });
      if (step % every == 0 && step < steps) save();
    }
    if (!selection.enabled())
      writeAtomically(run.dir.policy(c),
                      [&](const std::string& tmp) { trainer.policy().save(tmp); });
    run.timer.add(msg("iql_cluster_", c), secondsSince(t0));
  };
  const int threads = std::max(1, std::min<int>(workers, static_cast<int>(clusters.size())));
  const nn::ScopedBlasThreads blas(threads > 1 ? 1 : nn::blasThreads());
  parallelFor(static_cast<int>(clusters.size()), threads,
              [&](int i, int) { train_cluster(clusters[i]); });
}

}  // namespace

TrainRequest storedRequest(const std::string& run_dir) {
  const RunDir dir(run_dir);
  if (!fs::exists(dir.request()))
    throw Error(msg("resume: ", run_dir, " holds no run (no ", dir.request().string(), ")"));
  const json j = json::parse(readText(dir.request()));
  TrainRequest r;
  r.run_dir = run_dir;
  r.run_id = j.at("run_id").get<std::string>();
  r.env = j.at("env").get<std::string>();
  r.k = j.at("k").get<int>();
  r.config_path = j.at("config_path").get<std::string>();
  r.config_yaml = j.at("config_yaml").get<std::string>();
  r.pool_path = j.at("pool_path").get<std::string>();
  r.labels_path = j.at("labels_path").get<std::string>();
  r.labels_db = j.at("labels_db").get<std::string>();
  return r;
}

void checkRequest(const TrainRequest& r) {
  if (r.k < 1) throw Error(msg("k: ", r.k, " is not >= 1"));
  world::makeEnv(r.env);  // throws naming the env and the known ones
  if (r.run_dir.empty()) throw Error("run_dir: empty");
  if (r.pool_path.empty() || !fs::exists(r.pool_path))
    throw Error(msg("pool_path: '", r.pool_path, "' does not exist"));
  if (r.labels_path.empty() == r.labels_db.empty())
    throw Error(msg("labels: give exactly one of labels_path ('", r.labels_path,
                    "') and labels_db ('", r.labels_db, "')"));
  if (!r.labels_db.empty() && !fs::exists(r.labels_db))
    throw Error(msg("labels_db: '", r.labels_db, "' does not exist"));
  if (!r.labels_path.empty() && !fs::exists(r.labels_path))
    throw Error(msg("labels_path: '", r.labels_path, "' does not exist"));
  if (r.config_path.empty() || !fs::exists(r.config_path))
    throw Error(msg("config_path: '", r.config_path, "' does not exist"));
  readStageConfigs(effectiveConfig(r));  // throws naming the file and the key
  const RunDir dir(r.run_dir);
  // A resumed run trains on its snapshot of the labels, whatever the store holds now.
  const data::LabelSet labels =
      fs::exists(dir.labels()) ? data::loadLabels(dir.labels().string()) : requestLabels(r);
  const int users = usersWithLabels(labels);
  if (r.k > users)
    throw Error(msg("k: ", r.k, " is larger than the ", users, " users with labels"));
  if (!labels.meta.env.empty() && labels.meta.env != r.env)
    throw Error(msg("env: '", r.env, "' but the labels are for '", labels.meta.env, "'"));
}

TrainResult train(const TrainRequest& r,
                  const std::function<void(const TrainProgress&)>& on_progress,
                  const std::atomic<bool>* cancel) {
  checkRequest(r);
  nn::warmBlas();
  const RunDir dir(r.run_dir);
  const std::string run_id = r.run_id.empty() ? fs::path(r.run_dir).filename().string() : r.run_id;
  if (fs::exists(dir.request())) {
    if (!r.resume)
      throw Error(msg("run_dir: ", r.run_dir, " already holds a run (resume it, or use another)"));
    checkSameRun(dir, r, run_id);
  } else {
    fs::create_directories(dir.root());
    writeTextAtomically(dir.request(), requestJson(r, run_id).dump(1));
  }
  const Config config = effectiveConfig(r);
  if (!fs::exists(dir.config())) writeTextAtomically(dir.config(), config.dump() + "\n");
  if (!fs::exists(dir.labels()))
    writeAtomically(dir.labels(),
                    [&](const std::string& tmp) { data::saveLabels(tmp, requestLabels(r)); });
  ProgressReporter progress(on_progress);
  StageTimer timer(dir);
  Run run{r,
          run_id,
          dir,
          readStageConfigs(config),
          data::loadLabels(dir.labels().string()),
          data::loadPool(r.pool_path),
          progress,
          timer,
          cancel};
  if (run.pool.env != r.env)
    throw Error(
        msg("pool_path: ", r.pool_path, " holds env '", run.pool.env, "', not '", r.env, "'"));

  learning::Encoder encoder = sprStage(run);
  // The gate scores each head on held-out labels of its own users: hold them out of EM.
  const learning::HeldOutSplit split =
      learning::splitHeldOut(run.labels, run.cfg.gate.heldout_share,
                             nn::deriveSeed(run.cfg.clustering.em.seed, kHeldOutStream));
  learning::RewardHeads heads;
  const EmCheckpoint em = emStage(run, encoder, split.train, heads);
  const std::vector<int> served = servedClusters(em.result.z, r.k, run.cfg.deploy.empty_clusters);
  const std::vector<std::vector<float>> rewards = relabelStage(run, encoder, heads);
  // Every cluster trains at once, one BLAS thread each: with K = 3 on two cores no core idles
  // while the last cluster trains alone (measured: 25% shorter IQL stage than two workers).
  iqlStage(run, rewards, served, static_cast<int>(served.size()));
  if (run.cfg.snapshot_selection.enabled()) selectStage(run, encoder, heads, served);
  const learning::LabelledSegments heldout =
      learning::labelledSegmentsFrom(split.heldout, run.pool, encoder);
  const deploy::GateResult gate = validateStage(run, encoder, heads, heldout, em, served);
  const std::string bundle = bundleStage(run, gate, served);

  TrainResult result;
  result.run_id = run_id;
  result.bundle_dir = bundle;
  const bool withhold = run.cfg.deploy.failed_clusters == deploy::FailedClusters::kWithhold;
  int bundled = 0, withheld = 0;
  for (const deploy::ClusterGateResult& g : gate.clusters) {
    ClusterOutcome o;
    o.cluster = g.index;
    o.users = g.users;
    o.empty = g.empty;
    o.validated = g.validation.passed;
    o.withheld = isWithheld(g, run.cfg.deploy.failed_clusters);
    if (const deploy::ValidationCheck* f = g.firstFailed())
      o.failed_check = f->name + ": " + f->detail;
    else if (!o.validated)
      o.failed_check = "not served (empty, dropped)";
    const bool is_served = std::find(served.begin(), served.end(), g.index) != served.end();
    if (o.withheld)
      ++withheld;
    else if (is_served)
      ++bundled;
    result.clusters.push_back(std::move(o));
  }
  result.validated = bundled > 0 && (gate.passed || withhold);
  if (!result.validated)
    result.verdict = bundled == 0
                         ? "NOT validated: no cluster passed the gate, nothing to serve"
                         : "NOT validated: a served cluster failed the gate (see the report)";
  else if (withheld == 0)
    result.verdict =
        msg("validated: ", bundled, " of ", r.k, " clusters served, every one passed the gate");
  else
    result.verdict =
        msg("validated: ", bundled, " of ", r.k, " clusters served, every one passed the gate; ",
            withheld, " withheld (failed the gate: their users are assigned, not served)");
  result.user_ids = em.user_ids;
  result.assignment = em.result.z;
  for (Eigen::Index i = 0; i < em.result.gamma.rows(); ++i)  // row-major N x K
    for (Eigen::Index c = 0; c < em.result.gamma.cols(); ++c)
      result.responsibilities.push_back(em.result.gamma(i, c));
  result.stage_seconds = timer.all();
  return result;
}

}  // namespace prec::pipeline
