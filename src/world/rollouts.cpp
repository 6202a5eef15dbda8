#include "world/rollouts.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <mujoco/mujoco.h>

#include "nn/rng.h"
#include "util/error.h"
#include "world/env.h"

namespace prec::world {
namespace {

// Index of the first non-finite entry, or -1.
template <typename Vec>
int firstNonFinite(const Vec& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return static_cast<int>(i);
  return -1;
}

std::string nonFiniteDetail(int step, const char* what, int index, double value) {
  return msg("step ", step, ": ", what, "[", index, "] is ", value);
}

// Appends column t of a growing matrix, doubling its capacity as needed.
void ensureColumns(Eigen::MatrixXf& m, int needed) {
  if (m.cols() < needed)
    m.conservativeResize(Eigen::NoChange, std::max<Eigen::Index>(needed, 2 * m.cols()));
}

RolloutEpisode runEpisode(Env& env, const ActionFn& action_fn, std::uint64_t seed, int max_steps) {
  RolloutEpisode ep;
  ep.seed = seed;
  ep.max_steps = max_steps;
  const int obs_dim = env.obsDim(), act_dim = env.actDim();
  ep.states.resize(obs_dim, 64);
  ep.actions.resize(act_dim, 64);
  Eigen::VectorXf obs = env.reset(seed).cast<float>();
  Eigen::VectorXf action(act_dim);
  int t = 0;
  for (; t < max_steps; ++t) {
    if (const int i = firstNonFinite(obs); i >= 0) {
      ep.non_finite = true;
      ep.non_finite_detail = nonFiniteDetail(t, "observation", i, obs[i]);
      break;
    }
    action.setZero();
    action_fn(obs.data(), action.data());
    if (const int i = firstNonFinite(action); i >= 0) {
      ep.non_finite = true;
      ep.non_finite_detail = nonFiniteDetail(t, "action", i, action[i]);
      break;
    }
    const StepResult r = env.step(action.cast<double>());
    if (!std::isfinite(r.reward)) {
      ep.non_finite = true;
      ep.non_finite_detail = nonFiniteDetail(t, "reward", 0, r.reward);
      break;
    }
    ensureColumns(ep.states, t + 1);
    ensureColumns(ep.actions, t + 1);
    ep.states.col(t) = obs;
    ep.actions.col(t) = action;
    ep.rewards.push_back(r.reward);
    obs = r.obs.cast<float>();
    if (r.terminated) {
      ep.terminated = true;
      ++t;
      break;
    }
    if (r.truncated) {
      ++t;
      break;
    }
  }
  ep.states.conservativeResize(Eigen::NoChange, t);
  ep.actions.conservativeResize(Eigen::NoChange, t);
  return ep;
}

}  // namespace

std::uint64_t episodeSeed(std::uint64_t seed, int episode) {
  return nn::deriveSeed(seed, static_cast<std::uint64_t>(episode));
}

std::vector<RolloutEpisode> rolloutEpisodes(const std::string& env_name, const ActionFn& action_fn,
                                            int episodes, std::uint64_t seed, int max_steps) {
  if (episodes < 0) throw Error(msg("rollouts: episodes ", episodes, " must be >= 0"));
  if (max_steps < 0) throw Error(msg("rollouts: max_steps ", max_steps, " must be >= 0"));
  if (!action_fn) throw Error("rollouts: action_fn is empty");
  std::unique_ptr<Env> env = makeEnv(env_name);
  const int budget = max_steps == 0 ? env->maxSteps() : std::min(max_steps, env->maxSteps());
  std::vector<RolloutEpisode> out;
  out.reserve(episodes);
  for (int e = 0; e < episodes; ++e)
    out.push_back(runEpisode(*env, action_fn, episodeSeed(seed, e), budget));
  return out;
}

ActionBounds actionBounds(const std::string& env_name) {
  std::unique_ptr<Env> env = makeEnv(env_name);
  const mjModel* m = env->model();
  ActionBounds b;
  b.low.resize(m->nu);
  b.high.resize(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    const bool limited = m->actuator_ctrllimited[i];
    b.low[i] = limited ? m->actuator_ctrlrange[2 * i] : -INFINITY;
    b.high[i] = limited ? m->actuator_ctrlrange[2 * i + 1] : INFINITY;
  }
  return b;
}

}  // namespace prec::world
