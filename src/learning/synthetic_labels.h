#pragma once
// A synthetic labelled data set with known groups, for tests and the EM benchmark (no pool,
// no encoder needed). Segment s has a latent mean mu_s ~ N(0, I_d); its per-step features
// are mu_s + noise_scale * N(0, I_d); its descriptors are phi_s = sigmoid(mu_s[0..2]).
// Users fall in `groups` groups (user i in group i % groups); group g weighs phi by the
// simplex point kGroupWeights[g % 3] and a user labels y = 1[w_g . phi_s > 0.5].
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "learning/labelled_segments.h"

namespace prec::learning {

struct SyntheticSpec {
  int users = 12;
  int labels_per_user = 30;
  int groups = 2;
  int segments = 200;
  int segment_length = 10;
  int feature_dim = 16;
  double noise_scale = 0.5;
  std::uint64_t seed = 0;
};

struct SyntheticSet {
  LabelledSegments data;
  Eigen::MatrixXd phi;     // S x 3
  Eigen::MatrixXd w;       // N x 3 ground-truth weights
  std::vector<int> group;  // N true groups
};

SyntheticSet makeSyntheticSet(const SyntheticSpec& spec);

// Fraction of user pairs on which two partitions agree (same vs different cluster): the
// Rand index, 1 for a perfect recovery up to relabelling.
double randIndex(const std::vector<int>& a, const std::vector<int>& b);

}  // namespace prec::learning
