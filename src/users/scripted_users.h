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

// The data: section of a run config (config/paper.yaml): how many scripted users label how
// many segments each, and the label threshold eta.
struct DataConfig {
  int users = 0;
  int labels_per_user = 0;
  double eta = 0;
};
DataConfig dataConfigFrom(const ConfigSection& section);

// One sampling run.
struct SampleConfig {
  std::string dist;  // two_groups | three_groups | edge | random
  int users = 0;
  int labels_per_user = 0;
  std::uint64_t seed = 0;
  double eta = 0;
  std::string pool_path;  // recorded in the file's metadata
};
SampleConfig sampleConfig(const DataConfig& data, const std::string& dist, std::uint64_t seed);

struct UsersConfig {
  DescriptorConfig descriptors;
  PreferencesConfig preferences;
  NoiseLevel noise;
};

// The scripted-user model for one env and noise level, from its three files: the descriptor
// constants (config/descriptors.yaml), the preference distributions (config/users.yaml) and
// the noise levels of the run config (its noise: section).
UsersConfig usersConfigFor(const std::string& env, int noise_level, const Config& descriptors,
                           const Config& users, const Config& run);

struct SampledLabels {
  data::LabelSet labels;
  data::GroundTruth truth;
};

// User i is "user<i>" (zero-padded). Each user draws labels_per_user distinct segments of
// the pool with its own stream seeded from (seed, i); throws prec::Error naming the value
// when the pool has fewer segments or the pool's env differs from the descriptors' env.
SampledLabels sampleUsers(const SampleConfig& spec, const data::Pool& pool, const UsersConfig& cfg);

// The segment row j of a pool as a descriptor view.
SegmentView segmentView(const data::Pool& pool, std::int64_t j);

// Independent stream for an index under one seed (splitmix64 of seed and index).
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace prec::users
