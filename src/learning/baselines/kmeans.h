#pragma once
// The one k-means of the project (Lloyd's algorithm, k-means++ seeding, best of several
// restarts by inertia), used by every k-means-based baseline.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace prec::learning {

struct KMeansResult {
  std::vector<int> labels;  // n entries in [0, k)
  Eigen::MatrixXd centers;  // k x d
  double inertia = 0.0;     // sum of squared distances to the assigned centre
};

// points: n x d; `restarts` k-means++ starts (scikit-learn's n_init, baselines.kmeans_restarts),
// the lowest inertia wins. Needs 1 <= k <= n and restarts >= 1 (throws prec::Error
// otherwise). Lloyd's iterations stop after 300 or when the inertia improves by less than
// 1e-10 (relative), scikit-learn's limits. When a cluster empties
// during Lloyd's iterations it takes the point farthest from its centre, so a returned
// cluster is empty only if points coincide.
KMeansResult kmeans(const Eigen::MatrixXd& points, int k, std::uint64_t seed, int restarts);

}  // namespace prec::learning
