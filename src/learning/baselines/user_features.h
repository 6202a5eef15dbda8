#pragma once
// Per-user summaries of labelled segments shared by the feature-based baselines.
#include <Eigen/Core>

#include "learning/labelled_segments.h"

namespace prec::learning {

// For each user, the mean row of `segment_rows` (S x d) over the segments the user labelled
// good (value 1) and bad (value 0). Skipped (weight 0) and equal (0.5) labels count in
// neither set. A user with an empty set gets the mean over all labelled segments instead,
// so the summary stays defined (and uninformative) rather than NaN.
struct GoodBadMeans {
  Eigen::MatrixXd good;  // N x d
  Eigen::MatrixXd bad;   // N x d
};
GoodBadMeans goodBadMeans(const LabelledSegments& data, const Eigen::MatrixXd& segment_rows);

// Columns scaled to zero mean and unit variance (a constant column becomes 0), so no single
// coordinate dominates the k-means distance.
Eigen::MatrixXd standardizeColumns(const Eigen::MatrixXd& x);

}  // namespace prec::learning
