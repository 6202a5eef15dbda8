#include "users/scripted_users.h"

#include <cstdio>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "users/labeler.h"
#include "util/error.h"
#include "util/rng.h"

namespace prec::users {
namespace {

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
  return splitMix64Draw(seed, index);
}

DataConfig dataConfigFrom(const ConfigSection& section) {
  DataConfig c;
  c.users = section.get<int>("users");
  c.labels_per_user = section.get<int>("labels_per_user");
  c.eta = section.get<double>("eta");
  section.rejectUnknown();
  if (c.users < 1) section.fail("users", "must be at least 1");
  if (c.labels_per_user < 1) section.fail("labels_per_user", "must be at least 1");
  return c;
}

SampleConfig sampleConfig(const DataConfig& data, const std::string& dist, std::uint64_t seed) {
  SampleConfig s;
  s.dist = dist;
  s.users = data.users;
  s.labels_per_user = data.labels_per_user;
  s.seed = seed;
  s.eta = data.eta;
  return s;
}

UsersConfig usersConfigFor(const std::string& env, int noise_level, const Config& descriptors,
                           const Config& users, const Config& run) {
  UsersConfig c;
  c.descriptors = descriptorConfig(descriptorsConfigFrom(descriptors.section("descriptors")), env);
  c.preferences = preferencesConfigFrom(users.section("preferences"));
  c.noise = noiseLevel(noiseConfigFrom(run.section("noise")), noise_level);
  return c;
}

SegmentView segmentView(const data::Pool& pool, std::int64_t j) {
  if (j < 0 || j >= static_cast<std::int64_t>(pool.segment_starts.size()))
    throw Error(msg("segment ", j, " is not a row of the pool's ", pool.segment_starts.size(),
                    " segments"));
  const std::int64_t s = pool.segment_starts[j];
  return {pool.obs(s), pool.act(s), pool.segment_length, pool.obs_dim, pool.act_dim};
}

SampledLabels sampleUsers(const SampleConfig& spec, const data::Pool& pool,
                          const UsersConfig& cfg) {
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
