#pragma once
// The one k-means of the project (Lloyd's algorithm, k-means++ seeding, best of several
// restarts by inertia), used by every k-means-based baseline.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace prec::learning {

struct KMeansOptions {
  int restarts = 10;  // scikit-learn's n_init
  int max_iter = 300;
  double tol = 1e-10;  // stop when the inertia improves by less than this (relative)
};

struct KMeansResult {
  std::vector<int> labels;  // n entries in [0, k)
  Eigen::MatrixXd centers;  // k x d
  double inertia = 0.0;     // sum of squared distances to the assigned centre
};

// points: n x d. Needs 1 <= k <= n (throws prec::Error otherwise). When a cluster empties
// during Lloyd's iterations it takes the point farthest from its centre, so a returned
// cluster is empty only if points coincide.
KMeansResult kmeans(const Eigen::MatrixXd& points, int k, std::uint64_t seed,
                    const KMeansOptions& options = {});

}  // namespace prec::learning
