#include "learning/baselines/kmeans.h"

#include <limits>
#include <random>

#include "util/error.h"

namespace prec::learning {
namespace {

double sqDist(const Eigen::MatrixXd& a, Eigen::Index i, const Eigen::MatrixXd& b, Eigen::Index j) {
  double s = 0.0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    const double d = a(i, c) - b(j, c);
    s += d * d;
  }
  return s;
}

// k-means++: each new centre is a point drawn with probability proportional to D(x)^2.
Eigen::MatrixXd seedPlusPlus(const Eigen::MatrixXd& x, int k, std::mt19937_64& rng) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd centers(k, x.cols());
  std::uniform_int_distribution<Eigen::Index> first(0, n - 1);
  centers.row(0) = x.row(first(rng));
  std::vector<double> d2(n);
  for (Eigen::Index i = 0; i < n; ++i) d2[i] = sqDist(x, i, centers, 0);
  for (int c = 1; c < k; ++c) {
    double total = 0.0;
    for (double v : d2) total += v;
    Eigen::Index pick = 0;
    if (total > 0) {
      std::uniform_real_distribution<double> u(0.0, total);
      double r = u(rng), acc = 0.0;
      for (pick = 0; pick < n - 1; ++pick) {
        acc += d2[pick];
        if (acc > r) break;
      }
    } else {
      pick = first(rng);  // all points coincide with a centre already
    }
    centers.row(c) = x.row(pick);
    for (Eigen::Index i = 0; i < n; ++i) d2[i] = std::min(d2[i], sqDist(x, i, centers, c));
  }
  return centers;
}

constexpr int kMaxIter = 300;
constexpr double kTol = 1e-10;

KMeansResult lloyd(const Eigen::MatrixXd& x, Eigen::MatrixXd centers) {
  const Eigen::Index n = x.rows();
  const int k = static_cast<int>(centers.rows());
  KMeansResult r;
  r.labels.assign(n, 0);
  std::vector<double> dist(n);
  double prev = std::numeric_limits<double>::infinity();
  for (int it = 0; it < kMaxIter; ++it) {
    r.inertia = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = sqDist(x, i, centers, c);
        if (d < best) {
          best = d;
          r.labels[i] = c;
        }
      }
      dist[i] = best;
      r.inertia += best;
    }
    // Update; an emptied cluster takes the point farthest from its centre.
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, x.cols());
    std::vector<int> count(k, 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(r.labels[i]) += x.row(i);
      ++count[r.labels[i]];
    }
    for (int c = 0; c < k; ++c) {
      if (count[c] > 0) continue;
      Eigen::Index far = 0;
      for (Eigen::Index i = 1; i < n; ++i)
        if (dist[i] > dist[far] && count[r.labels[i]] > 1) far = i;
      --count[r.labels[far]];
      sum.row(r.labels[far]) -= x.row(far);
      r.labels[far] = c;
      dist[far] = 0.0;
      sum.row(c) = x.row(far);
      count[c] = 1;
    }
    for (int c = 0; c < k; ++c) centers.row(c) = sum.row(c) / count[c];
    if (prev - r.inertia <= kTol * std::max(1.0, r.inertia)) break;
    prev = r.inertia;
  }
  // Final assignment against the final centres keeps labels and inertia consistent.
  r.inertia = 0.0;
  std::vector<int> count(k, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    int arg = 0;
    for (int c = 0; c < k; ++c) {
      const double d = sqDist(x, i, centers, c);
      if (d < best) {
        best = d;
        arg = c;
      }
    }
    r.labels[i] = arg;
    ++count[arg];
    r.inertia += best;
  }
  r.centers = centers;
  return r;
}

}  // namespace

KMeansResult kmeans(const Eigen::MatrixXd& points, int k, std::uint64_t seed, int restarts) {
  if (k < 1 || k > points.rows())
    throw Error(msg("kmeans: k ", k, " is not in [1, ", points.rows(), "] (points)"));
  if (!points.allFinite()) throw Error("kmeans: points contain a non-finite value");
  if (restarts < 1) throw Error(msg("kmeans: restarts ", restarts, " is not >= 1"));
  std::mt19937_64 rng(seed);
  KMeansResult best;
  best.inertia = std::numeric_limits<double>::infinity();
  for (int r = 0; r < restarts; ++r) {
    KMeansResult run = lloyd(points, seedPlusPlus(points, k, rng));
    if (run.inertia < best.inertia) best = std::move(run);
  }
  return best;
}

}  // namespace prec::learning
