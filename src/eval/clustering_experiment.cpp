#include "eval/clustering_experiment.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "data/pool.h"
#include "eval/clustering_metrics.h"
#include "learning/baselines/clustering_method.h"
#include "learning/labelled_inputs.h"
#include "learning/spr_features.h"
#include "users/scripted_users.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::eval {
namespace fs = std::filesystem;
namespace {

std::string slug(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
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
learning::LabelledSegments buildInputs(const users::SampledLabels& s, const data::Pool& pool,
                                       learning::Encoder& encoder,
                                       const users::DescriptorConfig& desc, Eigen::MatrixXd* phi) {
  std::vector<std::int64_t> rows;
  learning::LabelledSegments d = learning::labelledSegmentsFrom(s.labels, pool, encoder, &rows);
  phi->resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t j = 0; j < rows.size(); ++j)
    phi->row(static_cast<Eigen::Index>(j)) =
        users::describe(desc, users::segmentView(pool, rows[j])).transpose();
  return d;
}

void writeRunJson(const fs::path& path, const RunScore& r, const Eigen::MatrixXd& w,
                  const std::vector<int>& z, const std::string& diagnostics) {
  fs::create_directories(path.parent_path());
  nlohmann::ordered_json users = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    users.push_back({{"w", {w(i, 0), w(i, 1), w(i, 2)}}, {"cluster", z[i]}});
  const nlohmann::ordered_json j = {{"env", r.env},
                                    {"dist", r.dist},
                                    {"seed", r.seed},
                                    {"k", r.k},
                                    {"method", r.method},
                                    {"sh", r.sh},
                                    {"ch", r.ch},
                                    {"defined", r.defined},
                                    {"non_empty", r.non_empty},
                                    {"seconds", r.seconds},
                                    {"users", users},
                                    {"diagnostics", nlohmann::ordered_json::parse(diagnostics)}};
  const fs::path tmp = path.string() + ".tmp";
  std::ofstream(tmp) << j.dump(1) << "\n";
  fs::rename(tmp, path);  // a run counts as finished only once its file is complete
}

RunScore readRunJson(const fs::path& path) {
  try {
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in);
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
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw Error(msg(path.string(), ": not a finished run (", e.what(), "); delete it to redo"));
  }
}

}  // namespace

std::vector<RunScore> runClusteringExperiment(const ClusteringExperimentConfig& spec) {
  std::vector<RunScore> out;
  const users::DataConfig data = users::dataConfigFrom(spec.config.section("data"));
  const learning::ClusteringConfig methods = learning::clusteringConfigFrom(spec.config);
  const std::uint64_t total = spec.envs.size() * spec.dists.size() * spec.seeds.size() *
                              spec.ks.size() * spec.methods.size();
  ProgressBar bar("clustering runs", total, spec.progress);
  for (const std::string& env : spec.envs) {
    const std::string pool_path = replaceEnv(spec.pool_pattern, env);
    std::unique_ptr<data::Pool> pool;
    std::unique_ptr<learning::Encoder> encoder;
    const users::UsersConfig ucfg =
        users::usersConfigFor(env, spec.noise_level, spec.descriptors, spec.users, spec.config);
    for (const std::string& dist : spec.dists)
      for (std::uint64_t seed : spec.seeds) {
        const fs::path dir =
            fs::path(spec.out_dir) / "runs" / env / dist / ("seed" + std::to_string(seed));
        std::unique_ptr<learning::LabelledSegments> inputs;
        Eigen::MatrixXd phi, w;
        for (int k : spec.ks)
          for (const std::string& method : spec.methods) {
            const fs::path file = dir / (slug(method) + "_k" + std::to_string(k) + ".json");
            bar.setNote(msg(env, " ", dist, " s", seed, " k", k, " ", method));
            if (fs::exists(file)) {
              out.push_back(readRunJson(file));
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
              inputs = std::make_unique<learning::LabelledSegments>(
                  buildInputs(s, *pool, *encoder, ucfg.descriptors, &phi));
            }
            const auto t0 = std::chrono::steady_clock::now();
            auto m = learning::makeClusteringMethod(method, methods);
            const std::vector<int> z = m->cluster({inputs.get(), &phi}, k, seed);
            RunScore r{env, dist, method, seed, k};
            r.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            r.non_empty = countClusters(z);
            r.defined = r.non_empty >= 2 && r.non_empty <= data.users - 1;
            if (r.defined) {
              r.sh = silhouetteScore(w, z);
              r.ch = calinskiHarabasz(w, z);
            }
            writeRunJson(file, r, w, z, m->diagnosticsJson());
            out.push_back(r);
            bar.advance();
          }
      }
  }
  bar.finish();
  return out;
}

}  // namespace prec::eval
