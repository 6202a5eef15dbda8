#pragma once
// The learner's view of one labelled data set on top of the frozen SPR features: every
// labelled segment once (its T per-step features), and the labels pointing at them. Built
// from a LabelSet (never ground truth) plus the feature cache; shared by the leaky EM and
// the clustering baselines.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nn/types.h"

namespace prec::learning {

struct LabelledSegments {
  int num_users = 0;
  int segment_length = 0;  // T
  // feature_dim x (S * T), column s*T + t = step t of segment s (nn's column-per-sample).
  nn::Matrix features;
  // (obs_dim + act_dim) x (S * T), the same layout: each step's raw [s; a]. Filled by
  // labelledSegmentsFrom (empty where segments are built otherwise); only PREC+'s
  // `features: spr+input-moments` reads it.
  nn::Matrix inputs;
  std::vector<int> user;      // per label: user row
  std::vector<int> segment;   // per label: segment index s into `features`
  std::vector<float> value;   // per label: 0, 0.5 or 1
  std::vector<float> weight;  // per label: 0 (skip) or 1

  int numLabels() const { return static_cast<int>(value.size()); }
  int numSegments() const {
    return segment_length > 0 ? static_cast<int>(features.cols() / segment_length) : 0;
  }
  int featureDim() const { return static_cast<int>(features.rows()); }
};

// Throws prec::Error naming the label and value when sizes or indices are inconsistent.
void validate(const LabelledSegments& data);

// Per-user lists of label indices (users with no label get an empty list).
std::vector<std::vector<int>> labelsByUser(const LabelledSegments& data);

// S x feature_dim: the mean over its T steps of each segment's features.
Eigen::MatrixXd segmentMeanFeatures(const LabelledSegments& data);
// The same for any per-step matrix in that layout: row s is the mean of columns [s*T, s*T + T).
Eigen::MatrixXd segmentMeans(const nn::Matrix& per_step, int segment_length);

}  // namespace prec::learning
