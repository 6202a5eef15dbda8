#pragma once
// The whole scripted-user model: preference weights, M segments per user drawn independently
// from the pool, clean labels from w_i . phi, and the B-Pref noise. The result is a label
// file's content (labels for learning, ground truth for evaluation).
#include <cstdint>
#include <string>

#include "data/label_io.h"
#include "data/pool.h"
#include "users/descriptors.h"
#include "users/noise.h"
#include "users/preference_dists.h"

namespace prec::users {

struct SampleSpec {
  std::string dist = "three_groups";
  int users = 30;
  int labels_per_user = 50;
  std::uint64_t seed = 0;
  double eta = 0.5;
  std::string pool_path;  // recorded in the file's metadata
};

struct UsersConfig {
  DescriptorParams descriptors;
  PreferenceParams preferences;
  NoiseLevel noise;
};

// Loads the three parts for one env and noise level from the given files
// (config/descriptors.yaml, config/users.yaml, config/paper.yaml).
UsersConfig loadUsersConfig(const std::string& env, int noise_level,
                            const std::string& descriptors_yaml, const std::string& users_yaml,
                            const std::string& paper_yaml);
// The same from the source tree's config/ folder.
UsersConfig loadUsersConfig(const std::string& env, int noise_level);

struct SampledLabels {
  data::LabelSet labels;
  data::GroundTruth truth;
};

// User i is "user<i>" (zero-padded). Each user draws labels_per_user distinct segments of
// the pool with its own stream seeded from (seed, i); throws prec::Error naming the value
// when the pool has fewer segments or the pool's env differs from the descriptors' env.
SampledLabels sampleUsers(const SampleSpec& spec, const data::Pool& pool, const UsersConfig& cfg);

// The segment row j of a pool as a descriptor view.
SegmentView segmentView(const data::Pool& pool, std::int64_t j);

// Independent stream for an index under one seed (splitmix64 of seed and index).
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace prec::users
