// `prec users ...`: scripted users (src/users). Thin: parsing and printing only.
//   sample       one label file for one env, distribution and noise level
//   sample-all   every env x distribution x noise level in one go
//   noise-rates  the realised share of labels changed per noise level and env pool
//   describe     descriptor spread of a pool (optionally a CSV of phi for the plot script)
//   calibrate    squash constants fitted to a pool, as YAML for config/descriptors.yaml
#include <cstdio>
#include <fstream>
#include <iostream>

#include "command.h"
#include "data/label_io.h"
#include "data/pool.h"
#include "robots/robot_info.h"
#include "users/noise_rates.h"
#include "users/preference_dists.h"
#include "users/scripted_users.h"
#include "users/spread.h"
#include "util/config.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec users sample --env E --dist D --noise 0|1|2 --seed S --pool FILE --out labels.h5\n"
    "                          [--users N] [--labels M] [--eta X] [--config DIR]\n"
    "       prec users sample-all --pools DIR_OR_PATTERN --out DIR [--users N --labels M\n"
    "                          --seed 0 --envs ENV,... (default: every robot)] [--config DIR]\n"
    "       prec users noise-rates --pools DIR_OR_PATTERN [--seeds 3 --users N --labels M]\n"
    "                          [--config DIR]\n"
    "       prec users describe --pool FILE [--csv phi.csv] [--config DIR]\n"
    "       prec users calibrate --pool FILE [--speed-quantile 50] [--holdout [--seed 0]]\n"
    "                        [--config DIR]\n"
    "  a pools pattern contains {env} (data/pools/{env}.h5); a directory means DIR/{env}.h5\n"
    "  --config DIR: descriptors.yaml, users.yaml and paper.yaml (noise levels; data: gives the\n"
    "  defaults of --users, --labels and --eta). Default ./config, then the installed\n"
    "  share/prec/config\n";

// The config folder: --config DIR here (the flag predates --config-dir elsewhere).
std::string usersConfigDir(const Flags& f) {
  if (f.has("config")) return f.get("config", "");
  return configDir(f);
}

users::UsersConfig config(const Flags& f, const std::string& env, int noise) {
  const std::string dir = usersConfigDir(f);
  return users::usersConfigFor(env, noise, Config::load(dir + "/descriptors.yaml"),
                               Config::load(dir + "/users.yaml"),
                               Config::load(dir + "/paper.yaml"));
}

users::DescriptorConfig descriptorsFor(const Flags& f, const std::string& env) {
  return users::descriptorConfig(
      users::descriptorsConfigFrom(
          Config::load(usersConfigDir(f) + "/descriptors.yaml").section("descriptors")),
      env);
}

std::string poolPath(const std::string& pattern, const std::string& env) {
  std::string p = pattern;
  const auto at = p.find("{env}");
  if (at == std::string::npos) return p + "/" + env + ".h5";
  return p.replace(at, 5, env);
}

int noiseFlag(const Flags& f) {
  const long long n = f.getInt("noise", 0);
  if (n < 0 || n > 2) throw Error(msg("flag --noise: ", n, " is not one of 0, 1, 2"));
  return static_cast<int>(n);
}

users::SampleConfig spec(const Flags& f, const std::string& dist) {
  const users::DataConfig data =
      users::dataConfigFrom(Config::load(usersConfigDir(f) + "/paper.yaml").section("data"));
  users::SampleConfig s = users::sampleConfig(data, dist, 0);
  s.users = static_cast<int>(f.getInt("users", s.users));
  s.labels_per_user = static_cast<int>(f.getInt("labels", s.labels_per_user));
  s.seed = static_cast<std::uint64_t>(f.getInt("seed", 0));
  s.eta = f.getDouble("eta", s.eta);
  if (s.users < 1) throw Error(msg("flag --users: ", s.users, " must be at least 1"));
  return s;
}

int sample(const Flags& f) {
  users::SampleConfig s = spec(f, f.require("dist"));
  s.pool_path = f.require("pool");
  const data::Pool pool = data::loadPool(s.pool_path);
  const std::string env = f.get("env", pool.env);
  if (env != pool.env)
    throw Error(msg("flag --env: '", env, "' but ", s.pool_path, " is a '", pool.env, "' pool"));
  const users::SampledLabels out = users::sampleUsers(s, pool, config(f, env, noiseFlag(f)));
  const std::string path = f.require("out");
  data::saveLabels(path, out.labels, out.truth);
  const users::ChangeCounts c = users::countChanges(out.labels, out.truth);
  std::printf("%s: %zu labels (%d users x %d) env %s dist %s noise %d seed %llu, %.1f%% changed\n",
              path.c_str(), out.labels.size(), s.users, s.labels_per_user, env.c_str(),
              s.dist.c_str(), out.labels.meta.noise_level, static_cast<unsigned long long>(s.seed),
              100.0 * c.share());
  return 0;
}

int sampleAll(const Flags& f) {
  const std::string pattern = f.require("pools");
  const std::string out_dir = f.require("out");
  const auto envs = splitList(f.get("envs", robots::robotNameList(",")));
  const auto& dists = users::distNames();
  ProgressBar bar("users sample-all", envs.size() * dists.size() * 3);
  for (const auto& env : envs) {
    users::SampleConfig s = spec(f, "");
    s.pool_path = poolPath(pattern, env);
    const data::Pool pool = data::loadPool(s.pool_path);
    for (int noise = 0; noise <= 2; ++noise) {
      const users::UsersConfig cfg = config(f, env, noise);
      for (const auto& dist : dists) {
        s.dist = dist;
        const users::SampledLabels out = users::sampleUsers(s, pool, cfg);
        data::saveLabels(msg(out_dir, "/", env, "_", dist, "_noise", noise, ".h5"), out.labels,
                         out.truth);
        bar.advance();
      }
    }
  }
  bar.finish();
  std::printf("wrote %zu label files to %s\n", envs.size() * dists.size() * 3, out_dir.c_str());
  return 0;
}

int noiseRates(const Flags& f) {
  const std::string pattern = f.require("pools");
  const int seeds = static_cast<int>(f.getInt("seeds", 3));
  const auto envs = splitList(f.get("envs", robots::robotNameList(",")));
  users::SampleConfig s = spec(f, "");  // every distribution in turn
  std::printf(
      "| env | noise | labels | changed | value changed | skipped | paper |"
      " stochastic | myopic | mistake | skip | equal |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& env : envs) {
    const data::Pool pool = data::loadPool(poolPath(pattern, env));
    for (int noise = 1; noise <= 2; ++noise) {
      const users::ChangeCounts c = users::poolChangeRates(pool, config(f, env, noise), s, seeds);
      std::printf("| %s | %d | %lld | %.1f%% | %.1f%% | %.1f%% | %s |", env.c_str(), noise,
                  static_cast<long long>(c.labels), 100.0 * c.share(),
                  100.0 * c.value_changed / c.labels, 100.0 * c.skipped / c.labels,
                  noise == 1 ? "~16%" : "~28%");
      // Per type: the share of that type's labels it changed.
      for (int t = 1; t <= 5; ++t)
        std::printf(" %.1f%% |", c.by_type[t] ? 100.0 * c.changed_by_type[t] / c.by_type[t] : 0.0);
      std::printf("\n");
    }
  }
  std::printf("(%d seeds x %zu distributions x %d users x %d labels per env and level)\n", seeds,
              users::distNames().size(), s.users, s.labels_per_user);
  return 0;
}

int describe(const Flags& f) {
  const data::Pool pool = data::loadPool(f.require("pool"));
  const users::DescriptorConfig p = descriptorsFor(f, pool.env);
  const Eigen::MatrixXd phi = users::describePool(pool, p);
  std::fputs(users::formatSpread(users::spreadOf(phi, p.names)).c_str(), stdout);
  if (f.has("csv")) {
    std::ofstream csv(f.get("csv", ""));
    if (!csv) throw Error(msg("flag --csv: cannot write ", f.get("csv", "")));
    csv << pool.env << "," << p.names[0] << "," << p.names[1] << "," << p.names[2] << "\n";
    for (Eigen::Index j = 0; j < phi.rows(); ++j)
      csv << j << "," << phi(j, 0) << "," << phi(j, 1) << "," << phi(j, 2) << "\n";
  }
  return 0;
}

// --holdout calibrates on one seeded half of the pool's episodes and checks the spread on the
// other half (users::splitSegmentsByEpisode).
int calibrate(const Flags& f) {
  const data::Pool pool = data::loadPool(f.require("pool"));
  const bool holdout = f.has("holdout");
  const users::SegmentHalves halves =
      holdout ? users::splitSegmentsByEpisode(pool, static_cast<std::uint64_t>(f.getInt("seed", 0)))
              : users::SegmentHalves{pool, pool};
  const users::DescriptorConfig p =
      users::calibrate(halves.fit, descriptorsFor(f, pool.env), f.getDouble("speed-quantile", 50));
  std::fputs(users::formatCalibration(p).c_str(), stdout);
  if (holdout)
    std::fprintf(stderr, "fitted on %zu segments, checked on the other %zu (split seed %s):\n",
                 halves.fit.segment_starts.size(), halves.check.segment_starts.size(),
                 f.get("seed", "0").c_str());
  std::fputs(users::formatSpread(users::describeSpread(halves.check, p)).c_str(), stderr);
  return 0;
}

int runUsers(const std::vector<std::string>& args) {
  if (args.size() < 2 || args[1] == "--help") {
    std::fputs(kUsage, stderr);
    return args.size() < 2 ? 2 : 0;
  }
  const std::string& sub = args[1];
  if (sub == "sample")
    return sample(Flags(args, 2,
                        {"env", "dist", "users", "labels", "noise", "seed", "pool", "out", "eta",
                         "config", "config-dir"}));
  if (sub == "sample-all")
    return sampleAll(
        Flags(args, 2,
              {"pools", "out", "users", "labels", "seed", "eta", "envs", "config", "config-dir"}));
  if (sub == "noise-rates")
    return noiseRates(Flags(
        args, 2,
        {"pools", "seeds", "users", "labels", "seed", "eta", "envs", "config", "config-dir"}));
  if (sub == "describe") return describe(Flags(args, 2, {"pool", "csv", "config", "config-dir"}));
  if (sub == "calibrate")
    return calibrate(
        Flags(args, 2, {"pool", "speed-quantile", "holdout", "seed", "config", "config-dir"}));
  std::fprintf(stderr, "prec users: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

const bool kRegistered = registerCommand(
    {"users", "scripted users: sample label files, noise rates, descriptors", &runUsers, kUsage});

}  // namespace
}  // namespace prec::cli
