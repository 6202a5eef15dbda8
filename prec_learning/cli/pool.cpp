// `prec pool ...`: trajectory pools (src/data/pool*, src/world/pool_generate). Thin: parsing
// and printing only.
//   generate   run the random/medium/expert behaviours on a robot into a pool file
//   import     convert a D4RL or Minari HDF5 file into a pool file
//   describe   size, tier and return statistics, and the descriptor-spread check
//   probe      run a few full episodes of one tier's behaviour (planner tuning)
//   merge      pool files of one robot, one after another, into one (optionally some tiers)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <utility>

#include "command.h"
#include "data/pool.h"
#include "data/pool_import.h"
#include "robots/robot_info.h"
#include "users/descriptors.h"
#include "users/spread.h"
#include "util/config.h"
#include "util/error.h"
#include "util/progress.h"
#include "world/pool_generate.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec pool generate --env E --out FILE [--transitions N] [--mix R:M:E] [--seed 0]\n"
    "                          [--threads N] [--segment-length N] [--gzip N] [--infos]\n"
    "                          [--config FILE] [--config-dir DIR] [--quiet]\n"
    "       prec pool import --format d4rl|minari FILE --out FILE [--env E]\n"
    "                          [--tier random|medium|expert|unknown] [--segment-length N]\n"
    "                          [--config FILE] [--config-dir DIR]\n"
    "       prec pool describe FILE [--no-spread] [--config-dir DIR]\n"
    "       prec pool merge FILE [FILE...] --out FILE [--tiers expert,medium] [--gzip N]\n"
    "       prec pool probe --env E [--tier expert] [--episodes 1] [--steps 1000] [--seed 0]\n"
    "                          [--threads N] [--config FILE] [--config-dir DIR]\n"
    "  --config: the generators (default DIR/pools.yaml, DIR = ./config or the installed\n"
    "  share/prec/config); its generate: section holds the defaults of transitions, mix,\n"
    "  segment-length, threads and gzip\n";

int generate(const Flags& f) {
  world::GenerateRequest o;
  o.env = f.require("env");
  const std::string out = f.require("out");
  o.config_path = configFile(f, "config", "pools.yaml");
  const world::GenerateConfig defaults =
      world::generateConfigFrom(Config::load(o.config_path).section("generate"));
  const long long n = f.getInt("transitions", static_cast<long long>(defaults.transitions));
  if (n <= 0) throw Error(msg("flag --transitions: value ", n, " is not positive"));
  o.transitions = static_cast<std::size_t>(n);
  o.mix = f.has("mix") ? world::parseMix(f.get("mix", "")) : defaults.mix;
  o.seed = static_cast<std::uint64_t>(f.getInt("seed", 0));
  o.threads = static_cast<int>(f.getInt("threads", defaults.threads));
  o.segment_length = static_cast<int>(f.getInt("segment-length", defaults.segment_length));
  o.infos = f.has("infos");
  const int gzip = static_cast<int>(f.getInt("gzip", defaults.gzip));
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar(msg("pool ", o.env), o.transitions, !f.has("quiet"));
  data::Pool pool = world::generatePool(o, [&](std::size_t done) { bar.set(done); });
  bar.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  data::savePool(pool, out, gzip);
  std::printf("wrote %s: %zu transitions, %zu episodes, %zu segments in %.1f s (%.1f min/100k)\n",
              out.c_str(), pool.size(), pool.episodes.size(), pool.segment_starts.size(), seconds,
              seconds / 60.0 * 1e5 / static_cast<double>(pool.size()));
  return 0;
}

int import(const Flags& f) {
  if (f.positional().size() != 1)
    throw Error(msg("pool import: expected one input FILE, got ", f.positional().size()));
  data::ImportConfig o;
  o.env = f.get("env", "");
  o.tier = data::parseTier(f.get("tier", "unknown"));
  const world::GenerateConfig defaults = world::generateConfigFrom(
      Config::load(configFile(f, "config", "pools.yaml")).section("generate"));
  o.segment_length = static_cast<int>(f.getInt("segment-length", defaults.segment_length));
  data::Pool pool = data::importPool(f.require("format"), f.positional()[0], o);
  const std::string out = f.require("out");
  data::savePool(pool, out);
  std::printf("wrote %s: %s, %zu transitions, %zu episodes, %zu segments\n", out.c_str(),
              pool.env.c_str(), pool.size(), pool.episodes.size(), pool.segment_starts.size());
  return 0;
}

// Several inputs are concatenated; --tiers then keeps only those tiers' episodes, so one input
// with --tiers is a tier filter.
int merge(const Flags& f) {
  const std::vector<std::string>& inputs = f.positional();
  const bool filter = f.has("tiers");
  if (inputs.empty() || (inputs.size() < 2 && !filter))
    throw Error(msg("pool merge: expected two or more input FILEs (or one with --tiers), got ",
                    inputs.size()));
  std::vector<data::Pool> parts;
  for (const std::string& path : inputs) parts.push_back(data::loadPool(path));
  // One input is only filtered: its generator is not wrapped as a merge of one.
  data::Pool pool = parts.size() == 1 ? std::move(parts[0]) : data::mergePools(parts, inputs);
  if (filter) {
    std::vector<data::Tier> tiers;
    for (const std::string& name : splitList(f.get("tiers", ""))) {
      try {
        tiers.push_back(data::parseTier(name));
      } catch (const Error& e) {
        throw Error(msg("flag --tiers: ", e.what()));
      }
    }
    if (tiers.empty()) throw Error("flag --tiers: empty list");
    pool = data::selectTiers(pool, tiers);
  }
  const std::string out = f.require("out");
  data::savePool(pool, out, static_cast<int>(f.getInt("gzip", 4)));
  std::printf("wrote %s: %s, %zu transitions, %zu episodes, %zu segments from %zu input file(s)\n",
              out.c_str(), pool.env.c_str(), pool.size(), pool.episodes.size(),
              pool.segment_starts.size(), parts.size());
  return 0;
}

int describe(const Flags& f) {
  if (f.positional().size() != 1)
    throw Error(msg("pool describe: expected one FILE, got ", f.positional().size()));
  const std::string path = f.positional()[0];
  data::Pool pool = data::loadPool(path);
  std::printf("%s: env %s, %zu transitions, %zu episodes, %zu segments of %d\n", path.c_str(),
              pool.env.c_str(), pool.size(), pool.episodes.size(), pool.segment_starts.size(),
              pool.segment_length);
  std::printf("seed %llu, code %s\n", static_cast<unsigned long long>(pool.seed),
              pool.code_version.c_str());
  struct TierStats {
    std::size_t episodes = 0, transitions = 0, falls = 0;
    double sum = 0, min = 1e300, max = -1e300;
  };
  std::map<int, TierStats> tiers;
  for (const auto& e : pool.episodes) {
    TierStats& t = tiers[static_cast<int>(e.tier)];
    ++t.episodes;
    t.transitions += e.length;
    t.falls += pool.terminals[e.start + e.length - 1] != 0;
    t.sum += e.ret;
    t.min = std::min(t.min, e.ret);
    t.max = std::max(t.max, e.ret);
  }
  std::printf("%-8s %8s %11s %6s %10s %10s %10s %8s\n", "tier", "episodes", "transitions", "falls",
              "ret mean", "ret min", "ret max", "d4rl");
  for (const auto& [tier, t] : tiers) {
    const double mean = t.sum / static_cast<double>(t.episodes);
    std::printf("%-8s %8zu %11zu %6zu %10.1f %10.1f %10.1f %8.1f\n",
                data::tierName(static_cast<data::Tier>(tier)), t.episodes, t.transitions, t.falls,
                mean, t.min, t.max, robots::d4rlScore(pool.env, mean));
  }
  std::printf(
      "(returns of episodes cut at the tier's budget are partial; d4rl = normalised "
      "score of the mean return)\n");
  if (f.has("no-spread")) return 0;
  const users::DescriptorConfig params = users::descriptorConfig(
      users::descriptorsConfigFrom(
          Config::load(configDir(f) + "/descriptors.yaml").section("descriptors")),
      pool.env);
  users::SpreadStats spread = users::describeSpread(pool, params);
  std::printf("%s", users::formatSpread(spread).c_str());
  return 0;  // the verdict is printed; a failing spread is a finding, not a usage error
}

// Full episodes of one tier, each from its own reset seed: return, length, fall, D4RL
// score, mean forward speed and the CPU time per env step (all threads).
int probe(const Flags& f) {
  const std::string env_name = f.require("env");
  const data::Tier tier = data::parseTier(f.get("tier", "expert"));
  const long long episodes = f.getInt("episodes", 1), steps = f.getInt("steps", 1000);
  if (episodes <= 0 || steps <= 0)
    throw Error(msg("flags --episodes ", episodes, " / --steps ", steps, ": must be positive"));
  const auto seed = static_cast<std::uint64_t>(f.getInt("seed", 0));
  const std::string config = configFile(f, "config", "pools.yaml");
  const world::GenerateConfig defaults =
      world::generateConfigFrom(Config::load(config).section("generate"));
  const int threads = static_cast<int>(f.getInt("threads", defaults.threads));
  std::unique_ptr<world::Env> env = world::makeEnv(env_name);
  std::unique_ptr<world::Behaviour> behaviour =
      world::makeTierBehaviour(*env, config, static_cast<int>(tier), threads);
  double sum = 0;
  for (long long k = 0; k < episodes; ++k) {
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    world::EpisodeStats st = world::runEpisode(
        *env, *behaviour, seed + static_cast<std::uint64_t>(k), static_cast<int>(steps));
    const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    sum += st.ret;
    std::printf(
        "episode %lld: %d steps%s, return %.1f (d4rl %.1f), %.2f m/s, %.2f cpu-ms/step, "
        "%.2f wall-ms/step, style %s\n",
        k, st.length, st.fell ? " FELL" : "", st.ret, robots::d4rlScore(env_name, st.ret),
        st.distance / (st.length * env->dt()), 1e3 * cpu / st.length, 1e3 * wall / st.length,
        behaviour->episodeStyle().c_str());
    std::fflush(stdout);
  }
  const double mean = sum / static_cast<double>(episodes);
  std::printf("mean return %.1f, d4rl %.1f\n", mean, robots::d4rlScore(env_name, mean));
  return 0;
}

int runPool(const std::vector<std::string>& args) {
  if (args.size() < 2) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  const std::string sub = args[1];
  if (sub == "generate")
    return generate(Flags(args, 2,
                          {"env", "out", "transitions", "mix", "seed", "threads", "segment-length",
                           "gzip", "infos", "config", "config-dir", "quiet"}));
  if (sub == "import")
    return import(
        Flags(args, 2, {"format", "out", "env", "tier", "segment-length", "config", "config-dir"}));
  if (sub == "describe") return describe(Flags(args, 2, {"no-spread", "config-dir"}));
  if (sub == "merge") return merge(Flags(args, 2, {"out", "tiers", "gzip"}));
  if (sub == "probe")
    return probe(Flags(
        args, 2, {"env", "tier", "episodes", "steps", "seed", "threads", "config", "config-dir"}));
  std::fprintf(stderr, "prec pool: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

const bool kRegistered = registerCommand(
    {"pool", "generate, import, describe, probe or merge trajectory pools", &runPool, kUsage});

}  // namespace
}  // namespace prec::cli
