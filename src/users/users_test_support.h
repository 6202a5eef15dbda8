#pragma once
// Hand-made segments for the users tests: every per-step quantity is set so that the raw
// descriptors are known in closed form.
#include <string>
#include <vector>

#include "data/pool.h"
#include "users/descriptors.h"
#include "users/scripted_users.h"
#include "util/config.h"

namespace prec::users::testing {

// A file of the repository's config/ (found through the test-only PREC_TEST_ROOT).
inline Config repoConfig(const std::string& name) {
  return Config::load(std::string(PREC_TEST_ROOT) + "/config/" + name);
}
// The scripted-user model of config/ for one env and noise level (paper.yaml's noise).
inline UsersConfig repoUsersConfig(const std::string& env, int noise_level) {
  return usersConfigFor(env, noise_level, repoConfig("descriptors.yaml"), repoConfig("users.yaml"),
                        repoConfig("paper.yaml"));
}
// paper.yaml's data: section for three_groups with seed 0.
inline SampleConfig paperSample() {
  return sampleConfig(dataConfigFrom(repoConfig("paper.yaml").section("data")), "three_groups", 0);
}

// Hopper segment: constant pitch, every action entry `a`, every joint rate alternating
// +qd, -qd (so energy raw = |a qd|, posture raw = |pitch|, gait raw = 2).
struct HopperSegment {
  int length = 50;
  std::vector<float> obs, act;
  HopperSegment(double pitch, double a, double qd) : obs(length * 11, 0.0f), act(length * 3, a) {
    for (int t = 0; t < length; ++t) {
      obs[t * 11 + 0] = 1.25f;
      obs[t * 11 + 1] = static_cast<float>(pitch);
      for (int j = 0; j < 3; ++j) obs[t * 11 + 8 + j] = static_cast<float>(t % 2 ? -qd : qd);
    }
  }
  SegmentView view() const { return {obs.data(), act.data(), length, 11, 3}; }
};

// phi_k = 1 / (1 + raw_k): center 0, scale 1, eps 0.
inline DescriptorConfig unitParams(const std::string& env) {
  DescriptorConfig p;
  p.env = env;
  p.eps = 0;
  p.rate_tau = 0.1;
  for (auto& s : p.squash) s = {0.0, 1.0};
  return p;
}

// A hopper pool whose segments are the given hand-made segments, in order.
inline data::Pool hopperPool(const std::vector<HopperSegment>& segs) {
  data::Pool pool;
  pool.env = "hopper";
  pool.obs_dim = 11;
  pool.act_dim = 3;
  pool.segment_length = 50;
  for (const auto& s : segs) {
    pool.segment_starts.push_back(static_cast<std::int64_t>(pool.observations.size() / 11));
    pool.observations.insert(pool.observations.end(), s.obs.begin(), s.obs.end());
    pool.actions.insert(pool.actions.end(), s.act.begin(), s.act.end());
  }
  pool.rewards.assign(pool.observations.size() / 11, 0.0f);
  return pool;
}

}  // namespace prec::users::testing
