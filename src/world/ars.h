#pragma once
// Augmented Random Search (Mania, Guy & Recht 2018, variant V2-t) for a linear policy on one
// of our envs: each iteration perturbs the weights along `directions` Gaussian directions,
// runs one episode at +noise and one at -noise per direction (same reset seed), keeps the
// `top` directions by max(r+, r-), and steps the weights by step / (top * sigma_R) *
// sum (r+ - r-) delta. Observations are normalised by the running mean/std of every state
// seen in training. The result is the planner's prior (planner_mppi.h). Deterministic for a
// seed whatever the thread count: episode i depends only on its direction and reset seed.
#include <cstdint>
#include <functional>
#include <string>

#include "util/config.h"
#include "world/env.h"
#include "world/linear_policy.h"

namespace prec::world {

// An env's section of config/priors.yaml (every key required), then the run's own settings.
struct ArsConfig {
  int iterations = 0;
  int directions = 0;       // N
  int top = 0;              // b <= N
  double step = 0;          // alpha
  double noise = 0;         // nu
  double reward_shift = 0;  // subtracted from every step's reward in training (ARS removes
                            // the alive bonus, which otherwise rewards standing still)
  int max_steps = 0;        // episode cap
  // Set by the caller (`prec prior train` flags), not by the file:
  int eval_every = 0;  // iterations between noise-free evaluations (0: never)
  int eval_episodes = 3;
  int threads = 1;
  std::uint64_t seed = 0;
};
// Throws prec::Error naming the key and the file when one is missing or out of range.
ArsConfig arsConfigFrom(const ConfigSection& section);

struct ArsReport {
  int iteration = 0;          // 1-based, after the update
  double rollout_return = 0;  // mean env return (unshifted) of this iteration's 2N episodes
  double eval_return = 0;     // mean env return of the evaluation, when evaluated
  double eval_length = 0;     // mean episode length of the evaluation
  bool evaluated = false;
  long long env_steps = 0;  // total so far, evaluations included
};

// Throws prec::Error naming the setting when one is out of range.
void checkArsSettings(const ArsConfig& s);

// on_iteration (may be empty) sees every iteration's report and the updated policy.
LinearPolicy trainArs(
    const std::string& env, const ArsConfig& s,
    const std::function<void(const ArsReport&, const LinearPolicy&)>& on_iteration);

struct EpisodeOutcome {
  double env_return = 0;  // the env's own reward summed
  int length = 0;
  bool fell = false;
};
// One episode of p (actions clipped by the env) from reset(seed), at most max_steps long.
EpisodeOutcome runPolicyEpisode(Env& env, const LinearPolicy& p, std::uint64_t seed, int max_steps);

}  // namespace prec::world
