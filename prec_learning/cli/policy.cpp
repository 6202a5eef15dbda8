// `prec policy offline-rl`: the offline-RL sanity check of the IQL module. Trains IQL on a
// pool's own env reward (no preferences involved), then rolls the deterministic policy out in
// the env and reports its D4RL-normalised return beside the pool's medium-tier mean. Thin:
// parsing, printing and the rollout loop only (src/policy, world::rolloutEpisodes).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include "command.h"
#include "data/pool.h"
#include "policy/iql.h"
#include "robots/robot_info.h"
#include "util/config.h"
#include "util/error.h"
#include "util/progress.h"
#include "world/rollouts.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec policy offline-rl --pool FILE [--config FILE] [--config-dir DIR] [--steps N]\n"
    "                              [--episodes N] [--seed S] [--reward-scaling MODE]\n"
    "                              [--out policy.bin] [--quiet]\n"
    "  Trains IQL on the pool's env reward and reports the policy's D4RL-normalised return\n"
    "  over N seeded episodes (default 10) beside the pool's medium-tier mean.\n"
    "  --config  run config whose iql: section is read (default DIR/paper.yaml, DIR = ./config\n"
    "            or the installed share/prec/config)\n"
    "  --steps   gradient steps (default: iql.steps of the config)\n"
    "  --seed    IQL seed and rollout seed (default: iql.seed)\n"
    "  --reward-scaling  default return_range, the IQL reference's D4RL rule: the env reward\n"
    "            carries its own alive bonus (the config's mode is for learned rewards)\n"
    "  --out     also save the trained policy (kind prec_policy)\n";

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

int offlineRl(const Flags& f) {
  const std::string poolPath = f.require("pool");
  policy::IqlConfig config =
      policy::iqlConfigFrom(Config::load(configFile(f, "config", "paper.yaml")).section("iql"));
  config.steps = f.getInt("steps", config.steps);
  config.seed = static_cast<std::uint64_t>(f.getInt("seed", static_cast<long long>(config.seed)));
  config.reward_scaling = f.get("reward-scaling", "return_range");
  const long long episodes = f.getInt("episodes", 10);
  if (episodes < 1) throw Error(msg("--episodes: value ", episodes, " is not >= 1"));
  const std::string out = f.get("out", "");
  const bool quiet = f.has("quiet");
  config.validate();

  const data::Pool pool = data::loadPool(poolPath);
  const policy::IqlDataset dataset = policy::iqlDatasetFrom(pool, pool.rewards);
  std::vector<double> medium;
  for (const data::Episode& e : pool.episodes)
    if (e.tier == data::Tier::kMedium) medium.push_back(e.ret);
  std::printf("offline-rl: %s, %zu transitions (obs %d, act %d), %zu episodes (%zu medium)\n",
              poolPath.c_str(), pool.size(), pool.obs_dim, pool.act_dim, pool.episodes.size(),
              medium.size());

  policy::IqlTrainer trainer(dataset, config);
  std::printf("iql: %ld steps, batch %d, hidden", config.steps, config.batch);
  for (int h : config.hidden) std::printf(" %d", h);
  std::printf(", tau %g, beta %g, reward x %.4g%+.4g, seed %llu\n", config.expectile,
              config.temperature, trainer.rewardScale().scale, trainer.rewardScale().shift,
              static_cast<unsigned long long>(config.seed));
  ProgressBar bar("iql steps", static_cast<std::uint64_t>(config.steps), !quiet);
  const auto t0 = std::chrono::steady_clock::now();
  trainer.runSteps(config.steps, [&](long step, const policy::IqlLosses& l) {
    if (step % 100 == 0) bar.setNote(msg("V ", l.value, " Q ", l.q, " pi ", l.actor));
    bar.advance();
  });
  bar.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const policy::IqlLosses& l = trainer.lastLosses();
  std::printf(
      "trained in %.1f s (%.2f ms/step, %.1f s per 1000 steps); last losses V %.4g, Q "
      "%.4g, actor %.4g, mean V %.4g, mean weight %.3g\n",
      seconds, 1000.0 * seconds / double(config.steps), 1000.0 * seconds / double(config.steps),
      l.value, l.q, l.actor, l.mean_v, l.mean_weight);

  policy::Policy pi = trainer.policy();
  if (!out.empty()) {
    pi.save(out);
    std::printf("policy saved to %s\n", out.c_str());
  }
  const std::vector<world::RolloutEpisode> rollouts = world::rolloutEpisodes(
      pool.env, [&](const float* obs, float* action) { pi.act(obs, action); }, int(episodes),
      config.seed);
  std::vector<double> returns;
  std::printf("episode  seed                  steps  return     D4RL\n");
  for (std::size_t e = 0; e < rollouts.size(); ++e) {
    const world::RolloutEpisode& r = rollouts[e];
    const double ret = std::accumulate(r.rewards.begin(), r.rewards.end(), 0.0);
    returns.push_back(ret);
    std::printf(
        "%7zu  %-20llu  %5d  %9.2f  %6.1f%s\n", e, static_cast<unsigned long long>(r.seed),
        r.length(), ret, robots::d4rlScore(pool.env, ret),
        r.non_finite ? ("  " + r.non_finite_detail).c_str() : (r.terminated ? "  (fell)" : ""));
  }
  const double policyReturn = mean(returns);
  std::printf("policy: mean return %.2f = %.1f D4RL over %lld episodes\n", policyReturn,
              robots::d4rlScore(pool.env, policyReturn), episodes);
  if (medium.empty())
    std::printf("pool:   no medium-tier episodes\n");
  else
    std::printf("pool:   medium-tier mean return %.2f = %.1f D4RL over %zu episodes\n",
                mean(medium), robots::d4rlScore(pool.env, mean(medium)), medium.size());
  return 0;
}

int runPolicy(const std::vector<std::string>& args) {
  if (args.size() < 2 || args[1] != "offline-rl") {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  return offlineRl(Flags(args, 2,
                         {"pool", "config", "config-dir", "steps", "episodes", "seed",
                          "reward-scaling", "out", "quiet"}));
}

const bool kRegistered =
    registerCommand({"policy", "IQL offline-RL sanity check on a pool's env reward (D4RL score)",
                     &runPolicy, kUsage});

}  // namespace
}  // namespace prec::cli
