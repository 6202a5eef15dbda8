#include "eval/clustering_experiment.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "data/pool.h"
#include "eval/clustering_metrics.h"
#include "eval/silhouette_bound.h"
#include "learning/baselines/clustering_method.h"
#include "learning/heldout.h"
#include "learning/labelled_inputs.h"
#include "learning/leaky_em.h"
#include "learning/spr_features.h"
#include "users/scripted_users.h"
#include "util/error.h"
#include "util/progress.h"
#include "util/rng.h"

namespace prec::eval {
namespace fs = std::filesystem;
namespace {

// Search effort of the attainable-SH bound: k-means++ starts per cluster count, each refined
// by local moves. An evaluation constant, not a method setting: it only decides how close the
// best-found partition of the true weights gets to the optimum (docs/learning.md).
constexpr int kBoundRestarts = 100;
constexpr std::uint64_t kStreamSilhouetteBound = 7001;
constexpr std::uint64_t kStreamHeldOutSplit = 7002;
constexpr std::uint64_t kStreamHeldOutHeads = 7003;

using nlohmann::json;
using nlohmann::ordered_json;
using CellKey = std::tuple<std::string, std::string, std::uint64_t, int>;  // env, dist, seed, K

std::string slug(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (c == '+')  // "PREC+" must not share PREC's run file
      out += out.empty() || out.back() == '-' ? "plus" : "-plus";
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

std::string replaceEnv(std::string pattern, const std::string& env) {
  const auto at = pattern.find("{env}");
  if (at != std::string::npos) pattern.replace(at, 5, env);
  return pattern;
}

// The frozen encoder of one env: trained once on the pool and cached under <out>/cache/.
learning::Encoder envEncoder(const data::Pool& pool, const ClusteringExperimentConfig& spec,
                             const std::string& env) {
  const fs::path path = fs::path(spec.out_dir) / "cache" / (env + "_spr_encoder.bin");
  if (fs::exists(path)) return learning::Encoder::load(path.string());
  fs::create_directories(path.parent_path());
  const learning::SprConfig cfg = learning::sprConfigFrom(spec.config.section("spr"));
  ProgressBar bar("spr " + env, static_cast<std::uint64_t>(cfg.epochs), spec.progress);
  learning::SprResult r =
      learning::trainSpr(learning::poolTransitions(pool), cfg, [&](int, double loss) {
        bar.setNote(msg("mse ", loss));
        bar.advance();
      });
  bar.finish();
  r.encoder.save(path.string());
  return r.encoder;
}

// Labels -> LabelledSegments over the distinct labelled segments, and their phi.
learning::LabelledSegments buildInputs(const data::LabelSet& labels, const data::Pool& pool,
                                       learning::Encoder& encoder,
                                       const users::DescriptorConfig& desc, Eigen::MatrixXd* phi) {
  std::vector<std::int64_t> rows;
  learning::LabelledSegments d = learning::labelledSegmentsFrom(labels, pool, encoder, &rows);
  phi->resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t j = 0; j < rows.size(); ++j)
    phi->row(static_cast<Eigen::Index>(j)) =
        users::describe(desc, users::segmentView(pool, rows[j])).transpose();
  return d;
}

void writeRunJson(const fs::path& path, const RunScore& r, const Eigen::MatrixXd& w,
                  const ScoredAssignments& z, const std::string& diagnostics) {
  fs::create_directories(path.parent_path());
  ordered_json users = ordered_json::array();
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    users.push_back({{"w", {w(i, 0), w(i, 1), w(i, 2)}},
                     {"cluster", z.seed_style[i]},
                     {"cluster_all_k", z.all_k[i]}});
  const ordered_json j = {
      {"env", r.env},
      {"dist", r.dist},
      {"seed", r.seed},
      {"k", r.k},
      {"method", r.method},
      {"sh", r.sh},
      {"ch", r.ch},
      {"defined", r.defined},
      {"non_empty", r.non_empty},
      {"sh_all_k", r.sh_all_k},  // NaN (unknown) is written as null
      {"sh_all_k_percent_of_bound", percentOfAllKBound(r)},
      {"sh_bound_all_k", r.bound_all_k},
      {"sh_bound_at_most_k", r.bound_at_most_k},
      {"empty_clusters",
       r.empty_clusters.empty() ? ordered_json() : ordered_json(r.empty_clusters)},
      {"heldout_share", r.heldout_share},
      {"heldout_accuracy", r.heldout_accuracy},  // null when nothing was held out
      {"seconds", r.seconds},
      {"users", users},
      {"diagnostics", ordered_json::parse(diagnostics)}};
  const fs::path tmp = path.string() + ".tmp";
  std::ofstream(tmp) << j.dump(1) << "\n";
  fs::rename(tmp, path);  // a run counts as finished only once its file is complete
}

double numberOrUnknown(const json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : RunScore::kUnknown;
}

// A finished run, and its users' true w (`w`). A run written before the all-K SH, the bounds
// and the rule were recorded reads as: all-K SH = SH when it used all K clusters, else
// unknown; bounds unknown (the caller computes them from w); rule "unrecorded" for a
// leaky-EM run.
RunScore readRunJson(const fs::path& path, Eigen::MatrixXd* w) {
  try {
    std::ifstream in(path);
    const json j = json::parse(in);
    RunScore r;
    r.env = j.at("env").get<std::string>();
    r.dist = j.at("dist").get<std::string>();
    r.method = j.at("method").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.k = j.at("k").get<int>();
    r.sh = j.at("sh").get<double>();
    r.ch = j.at("ch").get<double>();
    r.defined = j.at("defined").get<bool>();
    r.non_empty = j.at("non_empty").get<int>();
    r.seconds = j.at("seconds").get<double>();
    if (j.contains("sh_all_k"))
      r.sh_all_k = numberOrUnknown(j, "sh_all_k");
    else if (r.non_empty == r.k)
      r.sh_all_k = r.sh;
    r.bound_all_k = numberOrUnknown(j, "sh_bound_all_k");
    r.bound_at_most_k = numberOrUnknown(j, "sh_bound_at_most_k");
    if (j.contains("empty_clusters"))
      r.empty_clusters = j.at("empty_clusters").is_string()
                             ? j.at("empty_clusters").get<std::string>()
                             : std::string();
    else if (j.at("diagnostics").is_object() && j.at("diagnostics").contains("elbo_log"))
      r.empty_clusters = "unrecorded";
    if (j.contains("heldout_share")) r.heldout_share = j.at("heldout_share").get<double>();
    r.heldout_accuracy = numberOrUnknown(j, "heldout_accuracy");
    const json& users = j.at("users");
    w->resize(static_cast<Eigen::Index>(users.size()), 3);
    for (std::size_t i = 0; i < users.size(); ++i)
      for (int c = 0; c < 3; ++c)
        (*w)(static_cast<Eigen::Index>(i), c) = users.at(i).at("w").at(c).get<double>();
    return r;
  } catch (const json::exception& e) {
    throw Error(msg(path.string(), ": not a finished run (", e.what(), "); delete it to redo"));
  }
}

// Every head epoch of a leaky-EM run (the initial M-step and every iteration's): the budget
// the held-out refit gives each method's partition, so its heads are trained as much as PREC's.
int headEpochsOfEm(const learning::LeakyEmConfig& em) {
  return em.init_epochs + em.iterations * em.epochs_per_iteration;
}

fs::path runFile(const ClusteringExperimentConfig& spec, const std::string& env,
                 const std::string& dist, std::uint64_t seed, int k, const std::string& method) {
  return fs::path(spec.out_dir) / "runs" / env / dist / ("seed" + std::to_string(seed)) /
         (slug(method) + "_k" + std::to_string(k) + ".json");
}

// Throws prec::Error naming the first missing run and the count when any is missing.
void requireFinishedRuns(const ClusteringExperimentConfig& spec) {
  std::size_t missing = 0, total = 0;
  std::string first;
  for (const std::string& env : spec.envs)
    for (const std::string& dist : spec.dists)
      for (std::uint64_t seed : spec.seeds)
        for (int k : spec.ks)
          for (const std::string& method : spec.methods) {
            ++total;
            const fs::path file = runFile(spec, env, dist, seed, k, method);
            if (fs::exists(file)) continue;
            if (missing++ == 0) first = file.string();
          }
  if (missing > 0)
    throw Error(msg("finished runs only: ", missing, " of ", total, " runs are not finished, the ",
                    "first ", first, "; run without --finished-only to compute them"));
}

}  // namespace

std::vector<RunScore> runClusteringExperiment(const ClusteringExperimentConfig& spec) {
  if (spec.finished_runs_only) requireFinishedRuns(spec);
  std::vector<RunScore> out;
  const users::DataConfig data = users::dataConfigFrom(spec.config.section("data"));
  const learning::ClusteringConfig methods = learning::clusteringConfigFrom(spec.config);
  const std::uint64_t total = spec.envs.size() * spec.dists.size() * spec.seeds.size() *
                              spec.ks.size() * spec.methods.size();
  ProgressBar bar("clustering runs", total, spec.progress);
  // The bound depends on the users only, so it is computed once per (env, dist, seed, K).
  std::map<CellKey, SilhouetteBound> bounds;
  auto fillBound = [&](RunScore& r, const Eigen::MatrixXd& w) {
    if (r.k < 2 || r.k > w.rows() - 1) return;  // SH undefined at this K
    const CellKey key{r.env, r.dist, r.seed, r.k};
    auto it = bounds.find(key);
    if (it == bounds.end())
      it = bounds
               .emplace(key, silhouetteBound(w, r.k, kBoundRestarts,
                                             deriveSeed(r.seed, kStreamSilhouetteBound)))
               .first;
    r.bound_all_k = it->second.all_k;
    r.bound_at_most_k = it->second.at_most_k;
  };
  for (const std::string& env : spec.envs) {
    const std::string pool_path = replaceEnv(spec.pool_pattern, env);
    std::unique_ptr<data::Pool> pool;
    std::unique_ptr<learning::Encoder> encoder;
    const users::UsersConfig ucfg =
        users::usersConfigFor(env, spec.noise_level, spec.descriptors, spec.users, spec.config);
    for (const std::string& dist : spec.dists)
      for (std::uint64_t seed : spec.seeds) {
        std::unique_ptr<learning::LabelledSegments> inputs, heldout;
        Eigen::MatrixXd phi, w;
        for (int k : spec.ks)
          for (const std::string& method : spec.methods) {
            const fs::path file = runFile(spec, env, dist, seed, k, method);
            bar.setNote(msg(env, " ", dist, " s", seed, " k", k, " ", method));
            if (fs::exists(file)) {
              Eigen::MatrixXd stored_w;
              RunScore r = readRunJson(file, &stored_w);
              if (r.heldout_share != spec.heldout_share)
                throw Error(msg(file.string(), ": made with heldout_share ", r.heldout_share,
                                ", this experiment holds out ", spec.heldout_share,
                                "; use another --out or delete the run"));
              if (std::isnan(r.bound_all_k)) fillBound(r, stored_w);
              out.push_back(r);
              bar.advance();
              continue;
            }
            if (!inputs) {  // load pool, encoder, users and features only when needed
              if (!pool) pool = std::make_unique<data::Pool>(data::loadPool(pool_path));
              if (!encoder)
                encoder = std::make_unique<learning::Encoder>(envEncoder(*pool, spec, env));
              users::SampleConfig ss = users::sampleConfig(data, dist, seed);
              ss.pool_path = pool_path;
              const users::SampledLabels s = users::sampleUsers(ss, *pool, ucfg);
              w = s.truth.w;
              const learning::HeldOutSplit split = learning::splitHeldOut(
                  s.labels, spec.heldout_share, deriveSeed(seed, kStreamHeldOutSplit));
              inputs = std::make_unique<learning::LabelledSegments>(
                  buildInputs(split.train, *pool, *encoder, ucfg.descriptors, &phi));
              if (spec.heldout_share > 0)
                heldout = std::make_unique<learning::LabelledSegments>(
                    learning::labelledSegmentsFrom(split.heldout, *pool, *encoder));
            }
            const auto t0 = std::chrono::steady_clock::now();
            auto m = learning::makeClusteringMethod(method, methods);
            const std::vector<int> z = m->cluster({inputs.get(), &phi}, k, seed);
            RunScore r;
            r.env = env;
            r.dist = dist;
            r.method = method;
            r.seed = seed;
            r.k = k;
            r.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const std::string diagnostics = m->diagnosticsJson();
            const ScoredAssignments a =
                scoredAssignments(method, z, diagnostics, *inputs, k, methods.em.empty);
            r.empty_clusters = a.empty_clusters;
            r.non_empty = countClusters(a.seed_style);
            r.defined = r.non_empty >= 2 && r.non_empty <= data.users - 1;
            if (r.defined) {
              r.sh = silhouetteScore(w, a.seed_style);
              r.ch = calinskiHarabasz(w, a.seed_style);
            }
            const int used_all_k = countClusters(a.all_k);
            if (used_all_k >= 2 && used_all_k <= data.users - 1)
              r.sh_all_k = silhouetteScore(w, a.all_k);
            fillBound(r, w);
            r.heldout_share = spec.heldout_share;
            if (heldout)
              r.heldout_accuracy =
                  learning::partitionHeldOutAccuracy(
                      *inputs, *heldout, a.all_k, k, methods.reward_heads,
                      headEpochsOfEm(methods.em), deriveSeed(seed, kStreamHeldOutHeads))
                      .accuracy;
            writeRunJson(file, r, w, a, diagnostics);
            out.push_back(r);
            bar.advance();
          }
      }
  }
  bar.finish();
  return out;
}

double percentOfAllKBound(const RunScore& r) {
  if (std::isnan(r.sh_all_k) || std::isnan(r.bound_all_k) || !(r.bound_all_k > 0))
    return RunScore::kUnknown;
  return 100.0 * r.sh_all_k / r.bound_all_k;
}

ScoredAssignments scoredAssignments(const std::string& method, const std::vector<int>& z,
                                    const std::string& diagnostics_json,
                                    const learning::LabelledSegments& data, int k,
                                    learning::EmptyClusters rule) {
  const json diagnostics = json::parse(diagnostics_json);
  ScoredAssignments a;
  if (!diagnostics.is_object() || !diagnostics.contains("final_log_lik")) {
    a.seed_style = a.all_k = z;
    const int used = learning::countNonEmpty(z, k);
    if (used < k && used < static_cast<int>(z.size()))
      throw Error(msg(method, ": left ", k - used, " of ", k,
                      " clusters empty and reports no per-user fit to fill them from"));
    return a;
  }
  const json& rows = diagnostics.at("final_log_lik");
  if (rows.size() != z.size())
    throw Error(msg(method, ": diagnostics.final_log_lik has ", rows.size(), " rows for ", z.size(),
                    " users"));
  Eigen::MatrixXd log_lik(static_cast<Eigen::Index>(rows.size()), k);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int c = 0; c < k; ++c)
      log_lik(static_cast<Eigen::Index>(i), c) = rows.at(i).at(c).get<double>();
  // Labels that count for the per-label fit: the skipped ones (weight 0) do not.
  std::vector<int> labels_per_user(data.num_users, 0);
  for (int m = 0; m < data.numLabels(); ++m) labels_per_user[data.user[m]] += data.weight[m] > 0;
  a.seed_style = learning::hardAssignment(log_lik, learning::uniformLogPrior(k));
  a.all_k = a.seed_style;
  learning::reassignEmptyClusters(a.all_k, log_lik, labels_per_user, k);
  a.empty_clusters = rule == learning::EmptyClusters::kKeep ? "keep" : "reassign";
  const std::vector<int>& expected =
      rule == learning::EmptyClusters::kKeep ? a.seed_style : a.all_k;
  if (z != expected)
    throw Error(msg(method, ": its final assignment does not follow em.empty_clusters: ",
                    a.empty_clusters, " on its final log-likelihoods"));
  return a;
}

}  // namespace prec::eval
