// `prec prior ...`: the planner's linear-policy priors (src/world/ars.h, linear_policy.h).
// Thin: parsing and printing only.
//   train   ARS on one env, writing the policy (and optional checkpoints) as YAML
//   eval    noise-free episodes of a policy file: return, D4RL score, length, falls
#include <chrono>
#include <cstdio>

#include "command.h"
#include "robots/robot_info.h"
#include "util/config.h"
#include "util/error.h"
#include "util/progress.h"
#include "world/ars.h"
#include "world/pool_generate.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec prior train --env E --out FILE [--config FILE] [--config-dir DIR]\n"
    "                        [--iterations N] [--seed 0] [--threads 2] [--eval-every 10]\n"
    "                        [--checkpoint-every 0] [--quiet]\n"
    "  --config: ARS settings per env (default DIR/priors.yaml, DIR = ./config or the\n"
    "  installed share/prec/config)\n"
    "       prec prior eval FILE [--episodes 5] [--seed 100] [--steps 1000]\n";

world::ArsConfig readSettings(const Flags& f, const std::string& env) {
  world::ArsConfig s =
      world::arsConfigFrom(Config::load(configFile(f, "config", "priors.yaml")).section(env));
  s.iterations = static_cast<int>(f.getInt("iterations", s.iterations));
  s.seed = static_cast<std::uint64_t>(f.getInt("seed", 0));
  s.threads = static_cast<int>(f.getInt("threads", 2));
  s.eval_every = static_cast<int>(f.getInt("eval-every", 10));
  return s;
}

std::string checkpointPath(const std::string& out, int iteration) {
  const std::size_t dot = out.rfind('.');
  const std::string stem = dot == std::string::npos ? out : out.substr(0, dot);
  return msg(stem, ".iter", iteration, ".yaml");
}

int train(const Flags& f) {
  const std::string env = f.require("env"), out = f.require("out");
  const world::ArsConfig s = readSettings(f, env);
  const long long every = f.getInt("checkpoint-every", 0);
  const bool quiet = f.has("quiet");
  f.rejectUnknown();
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar(msg("ARS ", env), static_cast<std::uint64_t>(s.iterations), !quiet);
  auto notes = [&](const world::ArsReport& r) {
    return std::vector<std::pair<std::string, std::string>>{
        // Iteration k does not depend on the total, so this reproduces a checkpoint too.
        {"trained_by",
         msg("prec prior train --env ", env, " --seed ", s.seed, " --iterations ", r.iteration)},
        {"ars", msg("directions ", s.directions, " top ", s.top, " step ", s.step, " noise ",
                    s.noise, " reward_shift ", s.reward_shift, " max_steps ", s.max_steps)},
        {"iteration", msg(r.iteration)},
        {"env_steps", msg(r.env_steps)},
        {"eval_return", r.evaluated ? msg(r.eval_return) : std::string("not evaluated")}};
  };
  world::ArsReport last;
  world::LinearPolicy policy =
      world::trainArs(env, s, [&](const world::ArsReport& r, const world::LinearPolicy& p) {
        last = r;
        bar.set(static_cast<std::uint64_t>(r.iteration));
        if (r.evaluated) {
          bar.setNote(msg("eval ", static_cast<long long>(r.eval_return), " (len ",
                          static_cast<int>(r.eval_length), ")"));
          if (quiet || !bar.isTty())
            std::fprintf(stderr, "iteration %d: eval return %.1f, length %.0f, %lld env steps\n",
                         r.iteration, r.eval_return, r.eval_length, r.env_steps);
        }
        if (every > 0 && r.iteration % every == 0)
          world::saveLinearPolicy(p, checkpointPath(out, r.iteration), notes(r));
      });
  bar.finish();
  world::saveLinearPolicy(policy, out, notes(last));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "wrote %s: %d iterations, %lld env steps, %.1f s; last eval return %.1f (d4rl %.1f)\n",
      out.c_str(), last.iteration, last.env_steps, seconds, last.eval_return,
      robots::d4rlScore(env, last.eval_return));
  return 0;
}

int eval(const Flags& f) {
  if (f.positional().size() != 1)
    throw Error(msg("prior eval: expected one policy FILE, got ", f.positional().size()));
  world::LinearPolicy p = world::loadLinearPolicy(f.positional()[0]);
  const long long episodes = f.getInt("episodes", 5), steps = f.getInt("steps", 1000);
  const auto seed = static_cast<std::uint64_t>(f.getInt("seed", 100));
  f.rejectUnknown();
  if (episodes <= 0 || steps <= 0)
    throw Error(msg("flags --episodes ", episodes, " / --steps ", steps, ": must be positive"));
  std::unique_ptr<world::Env> env = world::makeEnv(p.env);
  if (env->obsDim() != p.obsDim() || env->actDim() != p.actDim())
    throw Error(msg(f.positional()[0], ": policy is ", p.actDim(), "x", p.obsDim(), ", ", p.env,
                    " needs ", env->actDim(), "x", env->obsDim()));
  double sum = 0;
  for (long long k = 0; k < episodes; ++k) {
    world::EpisodeOutcome o = world::runPolicyEpisode(*env, p, seed + static_cast<std::uint64_t>(k),
                                                      static_cast<int>(steps));
    sum += o.env_return;
    std::printf("episode %lld: %d steps%s, return %.1f (d4rl %.1f)\n", k, o.length,
                o.fell ? " FELL" : "", o.env_return, robots::d4rlScore(p.env, o.env_return));
  }
  const double mean = sum / static_cast<double>(episodes);
  std::printf("mean return %.1f, d4rl %.1f\n", mean, robots::d4rlScore(p.env, mean));
  return 0;
}

int runPrior(const std::vector<std::string>& args) {
  if (args.size() < 2) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  const std::string sub = args[1];
  if (sub == "train")
    return train(Flags(args, 2,
                       {"env", "out", "config", "config-dir", "iterations", "seed", "threads",
                        "eval-every", "checkpoint-every", "quiet"}));
  if (sub == "eval") return eval(Flags(args, 2, {"episodes", "seed", "steps"}));
  std::fprintf(stderr, "prec prior: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

const bool kRegistered = registerCommand(
    {"prior", "train (ARS) or evaluate the planner's linear-policy priors", &runPrior, kUsage});

}  // namespace
}  // namespace prec::cli
