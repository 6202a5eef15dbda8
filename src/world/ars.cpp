#include "world/ars.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "util/error.h"
#include "world/env.h"
#include "world/rollout_workers.h"

namespace prec::world {

namespace {

// Per-episode sums for the running observation statistics, merged in episode order.
struct ObsSums {
  Eigen::VectorXd sum, sq;
  double count = 0;
};

struct TrainingEpisode {
  EpisodeOutcome outcome;
  double shifted_return = 0;
  ObsSums obs;
};

// The one episode loop: on_step(obs, reward) sees each step's observation (the one the policy
// acted on) and the reward that step earned.
template <typename OnStep>
EpisodeOutcome policyEpisode(Env& env, const LinearPolicy& p, std::uint64_t seed, int max_steps,
                             OnStep&& on_step) {
  EpisodeOutcome out;
  Eigen::VectorXd obs = env.reset(seed);
  Eigen::VectorXd u(env.actDim());
  for (int t = 0; t < max_steps; ++t) {
    p.act(obs.data(), u.data());
    StepResult r = env.step(u);
    on_step(obs, r.reward);
    out.env_return += r.reward;
    ++out.length;
    obs = std::move(r.obs);
    if (r.terminated) out.fell = true;
    if (r.terminated || r.truncated) break;
  }
  return out;
}

TrainingEpisode runTrainingEpisode(Env& env, const LinearPolicy& p, std::uint64_t seed,
                                   const ArsConfig& s) {
  TrainingEpisode e;
  e.obs.sum = Eigen::VectorXd::Zero(env.obsDim());
  e.obs.sq = Eigen::VectorXd::Zero(env.obsDim());
  e.outcome =
      policyEpisode(env, p, seed, s.max_steps, [&](const Eigen::VectorXd& obs, double reward) {
        e.obs.sum += obs;
        e.obs.sq += obs.cwiseAbs2();
        e.obs.count += 1;
        e.shifted_return += reward - s.reward_shift;
      });
  return e;
}

}  // namespace

ArsConfig arsConfigFrom(const ConfigSection& section) {
  ArsConfig c;
  c.iterations = section.get<int>("iterations");
  c.directions = section.get<int>("directions");
  c.top = section.get<int>("top");
  c.step = section.get<double>("step");
  c.noise = section.get<double>("noise");
  c.reward_shift = section.get<double>("reward_shift");
  c.max_steps = section.get<int>("max_steps");
  section.rejectUnknown();
  if (c.iterations < 1) section.fail("iterations", "is not >= 1");
  if (c.directions < 1) section.fail("directions", "is not >= 1");
  if (c.top < 1 || c.top > c.directions) section.fail("top", "is not in 1..directions");
  if (!(c.step > 0)) section.fail("step", "is not > 0");
  if (!(c.noise > 0)) section.fail("noise", "is not > 0");
  if (c.max_steps < 1) section.fail("max_steps", "is not >= 1");
  return c;
}

EpisodeOutcome runPolicyEpisode(Env& env, const LinearPolicy& p, std::uint64_t seed,
                                int max_steps) {
  return policyEpisode(env, p, seed, max_steps, [](const Eigen::VectorXd&, double) {});
}

void checkArsSettings(const ArsConfig& s) {
  auto need = [](bool ok, const char* field, double v, const char* rule) {
    if (!ok) throw Error(msg("ARS setting '", field, "' is ", v, ": ", rule));
  };
  need(s.iterations >= 1, "iterations", s.iterations, "must be >= 1");
  need(s.directions >= 1, "directions", s.directions, "must be >= 1");
  need(s.top >= 1 && s.top <= s.directions, "top", s.top, "must be in [1, directions]");
  need(s.step > 0 && std::isfinite(s.step), "step", s.step, "must be > 0");
  need(s.noise > 0 && std::isfinite(s.noise), "noise", s.noise, "must be > 0");
  need(std::isfinite(s.reward_shift), "reward_shift", s.reward_shift, "must be finite");
  need(s.max_steps >= 1, "max_steps", s.max_steps, "must be >= 1");
  need(s.eval_every >= 0, "eval_every", s.eval_every, "must be >= 0");
  need(s.eval_episodes >= 1, "eval_episodes", s.eval_episodes, "must be >= 1");
  need(s.threads >= 1, "threads", s.threads, "must be >= 1");
}

LinearPolicy trainArs(
    const std::string& env_name, const ArsConfig& s,
    const std::function<void(const ArsReport&, const LinearPolicy&)>& on_iteration) {
  checkArsSettings(s);
  RolloutWorkers workers(s.threads);
  std::vector<std::unique_ptr<Env>> envs;
  for (int w = 0; w < workers.threads(); ++w) envs.push_back(makeEnv(env_name));
  const int n_obs = envs[0]->obsDim(), n_act = envs[0]->actDim();
  LinearPolicy policy = zeroPolicy(env_name, n_obs, n_act);
  ObsSums seen{Eigen::VectorXd::Zero(n_obs), Eigen::VectorXd::Zero(n_obs), 0};

  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::MatrixXd> deltas(s.directions, Eigen::MatrixXd(n_act, n_obs));
  std::vector<std::uint64_t> reset_seeds(s.directions);
  std::vector<LinearPolicy> candidates(2 * s.directions, policy);
  std::vector<TrainingEpisode> episodes(2 * s.directions);
  long long env_steps = 0;

  for (int it = 1; it <= s.iterations; ++it) {
    for (int k = 0; k < s.directions; ++k) {
      for (Eigen::Index q = 0; q < deltas[k].size(); ++q) deltas[k].data()[q] = normal(rng);
      reset_seeds[k] = rng();
      for (int sign = 0; sign < 2; ++sign) {
        LinearPolicy& c = candidates[2 * k + sign];
        c = policy;
        c.weights += (sign == 0 ? s.noise : -s.noise) * deltas[k];
      }
    }
    workers.run(2 * s.directions, [&](int i, int w) {
      episodes[i] = runTrainingEpisode(*envs[w], candidates[i], reset_seeds[i / 2], s);
    });

    ArsReport report;
    report.iteration = it;
    std::vector<int> order(s.directions);
    std::iota(order.begin(), order.end(), 0);
    auto score = [&](int k) {
      return std::max(episodes[2 * k].shifted_return, episodes[2 * k + 1].shifted_return);
    };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score(a) > score(b); });
    double mean = 0, sq = 0;
    for (int r = 0; r < s.top; ++r)
      for (int sign = 0; sign < 2; ++sign) {
        const double v = episodes[2 * order[r] + sign].shifted_return;
        mean += v;
        sq += v * v;
      }
    mean /= 2 * s.top;
    const double sigma = std::sqrt(std::max(0.0, sq / (2 * s.top) - mean * mean));
    if (sigma > 1e-12) {
      Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n_act, n_obs);
      for (int r = 0; r < s.top; ++r) {
        const int k = order[r];
        g += (episodes[2 * k].shifted_return - episodes[2 * k + 1].shifted_return) * deltas[k];
      }
      policy.weights += s.step / (s.top * sigma) * g;
    }
    // Fold this iteration's states into the normalisation (V2), in episode order.
    for (const TrainingEpisode& e : episodes) {
      seen.sum += e.obs.sum;
      seen.sq += e.obs.sq;
      seen.count += e.obs.count;
      report.rollout_return += e.outcome.env_return / episodes.size();
      env_steps += e.outcome.length;
    }
    policy.obs_mean = seen.sum / seen.count;
    for (int i = 0; i < n_obs; ++i) {
      const double var = seen.sq[i] / seen.count - policy.obs_mean[i] * policy.obs_mean[i];
      policy.obs_std[i] = std::max(std::sqrt(std::max(var, 0.0)), 1e-3);
    }

    if (s.eval_every > 0 && (it % s.eval_every == 0 || it == s.iterations)) {
      std::vector<EpisodeOutcome> evals(s.eval_episodes);
      workers.run(s.eval_episodes, [&](int e, int w) {
        // Evaluation seeds are apart from the training draws, the same at every evaluation.
        evals[e] =
            runPolicyEpisode(*envs[w], policy, 0x5EED0000ull + s.seed * 1000 + e, s.max_steps);
      });
      for (const EpisodeOutcome& e : evals) {
        report.eval_return += e.env_return / evals.size();
        report.eval_length += static_cast<double>(e.length) / evals.size();
        env_steps += e.length;
      }
      report.evaluated = true;
    }
    report.env_steps = env_steps;
    if (on_iteration) on_iteration(report, policy);
  }
  return policy;
}

}  // namespace prec::world
