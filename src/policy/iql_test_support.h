#pragma once
// Shared fixtures of the policy tests: the paper's IQL config (read from config/paper.yaml, so
// the tests see the shipped keys) and small synthetic datasets.
#include <cmath>
#include <random>
#include <string>

#include "policy/iql.h"
#include "util/config.h"

namespace prec::policy::testing {

inline IqlConfig paperIqlConfig() {
  const Config config = Config::load(std::string(PREC_TEST_ROOT) + "/config/paper.yaml");
  return iqlConfigFrom(config.section("iql"));
}

// The best action of the one-step bandit below, a smooth step in the first state dimension.
inline float banditBestAction(float s0) {
  return 0.6f * std::tanh(4.0f * s0);
}

// One-step episodes: s ~ U[-1, 1]^obs, a ~ U[-1, 1]^act (the behaviour knows nothing),
// r = -|a - a*(s)|^2 with a*(s) = banditBestAction(s0) in every action dimension; every
// transition is terminal.
inline IqlDataset banditDataset(int n, int obs, int act, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  IqlDataset d;
  d.states.resize(obs, n);
  d.actions.resize(act, n);
  d.rewards.resize(1, n);
  d.terminals.setOnes(1, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < obs; ++i) d.states(i, j) = u(rng);
    const float best = banditBestAction(d.states(0, j));
    float r = 0;
    for (int i = 0; i < act; ++i) {
      d.actions(i, j) = u(rng);
      r -= (d.actions(i, j) - best) * (d.actions(i, j) - best);
    }
    d.rewards(0, j) = r;
    d.episode_starts.push_back(j);
    d.episode_lengths.push_back(1);
  }
  d.next_states = d.states;
  return d;
}

}  // namespace prec::policy::testing
