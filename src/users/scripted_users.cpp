#include "users/scripted_users.h"

#include <cstdio>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include <yaml-cpp/yaml.h>

#include "users/labeler.h"
#include "util/error.h"

namespace prec::users {
namespace {

std::string configPath(const std::string& name) {
  return std::string(PREC_SOURCE_DIR) + "/config/" + name;
}

std::string userId(int i, int users) {
  const int width = users > 1 ? static_cast<int>(std::to_string(users - 1).size()) : 1;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "user%0*d", width, i);
  return buf;
}

// Descriptors of a segment with uniform and with myopic step weights, computed once.
struct DescriptorCache {
  const data::Pool& pool;
  const UsersConfig& cfg;
  std::vector<double> uniform, myopic;
  std::unordered_map<std::int64_t, std::pair<Eigen::Vector3d, Eigen::Vector3d>> cache;

  const std::pair<Eigen::Vector3d, Eigen::Vector3d>& get(std::int64_t j) {
    auto it = cache.find(j);
    if (it != cache.end()) return it->second;
    const SegmentView v = segmentView(pool, j);
    return cache[j] = {describe(cfg.descriptors, v, uniform), describe(cfg.descriptors, v, myopic)};
  }
};

// M distinct segment rows, uniformly (Floyd's algorithm keeps it O(M) for a big pool).
std::vector<std::int64_t> drawSegments(std::int64_t pool_segments, int m, std::mt19937_64& rng) {
  std::vector<std::int64_t> out;
  std::unordered_set<std::int64_t> seen;
  for (std::int64_t j = pool_segments - m; j < pool_segments; ++j) {
    std::int64_t r = std::uniform_int_distribution<std::int64_t>(0, j)(rng);
    if (!seen.insert(r).second) {
      seen.insert(j);
      r = j;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

UsersConfig loadUsersConfig(const std::string& env, int noise_level,
                            const std::string& descriptors_yaml, const std::string& users_yaml,
                            const std::string& paper_yaml) {
  UsersConfig c;
  c.descriptors = loadDescriptorParams(descriptors_yaml, env);
  c.preferences = loadPreferenceParams(users_yaml);
  c.noise = loadNoiseLevel(paper_yaml, noise_level);
  return c;
}

UsersConfig loadUsersConfig(const std::string& env, int noise_level) {
  return loadUsersConfig(env, noise_level, configPath("descriptors.yaml"), configPath("users.yaml"),
                         configPath("paper.yaml"));
}

SegmentView segmentView(const data::Pool& pool, std::int64_t j) {
  if (j < 0 || j >= static_cast<std::int64_t>(pool.segment_starts.size()))
    throw Error(msg("segment ", j, " is not a row of the pool's ", pool.segment_starts.size(),
                    " segments"));
  const std::int64_t s = pool.segment_starts[j];
  return {pool.obs(s), pool.act(s), pool.segment_length, pool.obs_dim, pool.act_dim};
}

SampledLabels sampleUsers(const SampleSpec& spec, const data::Pool& pool, const UsersConfig& cfg) {
  if (pool.env != cfg.descriptors.env)
    throw Error(
        msg("pool env '", pool.env, "' is not the descriptors' env '", cfg.descriptors.env, "'"));
  const auto segments = static_cast<std::int64_t>(pool.segment_starts.size());
  if (spec.labels_per_user < 1 || spec.labels_per_user > segments)
    throw Error(msg("labels per user ", spec.labels_per_user, " is not in 1..", segments,
                    " (the pool's segments)"));
  SampledLabels out;
  data::LabelSet& l = out.labels;
  l.meta = {pool.env, spec.dist, cfg.noise.level, spec.seed, spec.pool_path, pool.segment_length};
  out.truth.w = samplePreferences(spec.dist, spec.users, spec.seed, cfg.preferences);
  DescriptorCache phi{pool,
                      cfg,
                      uniformWeights(pool.segment_length),
                      myopicWeights(pool.segment_length, cfg.noise.myopic),
                      {}};
  for (int i = 0; i < spec.users; ++i) {
    l.user_ids.push_back(userId(i, spec.users));
    const Eigen::Vector3d w = out.truth.w.row(i).transpose();
    std::mt19937_64 rng(streamSeed(spec.seed, i));
    for (std::int64_t j : drawSegments(segments, spec.labels_per_user, rng)) {
      const auto& [uniform, myopic] = phi.get(j);
      const double s = score(w, uniform);
      const data::NoiseType type = drawNoiseType(cfg.noise, rng);
      const NoisyLabel y = applyNoise(type, s, score(w, myopic), spec.eta, cfg.noise, rng);
      l.user.push_back(i);
      l.segment.push_back(j);
      l.value.push_back(y.value);
      l.weight.push_back(y.weight);
      out.truth.clean_value.push_back(cleanLabel(s, spec.eta));
      out.truth.noise_type.push_back(y.type);
    }
  }
  return out;
}

}  // namespace prec::users
