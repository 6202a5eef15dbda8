// W-K-Means (Axis): per user, an l2-regularised logistic regression of the labels on
// [phi, 1] recovers a weight vector w_i in R^3 (the bias is not penalised, as in
// scikit-learn); the w_i are clustered with the shared k-means. The regression is solved
// by Newton's method on the convex objective
//   sum_m weight_m BCE(sigmoid(theta . x_m), y_m) + (l2 / 2) |w|^2
// (l2 = 1 matches scikit-learn's default C = 1). Equal labels enter as the soft target 0.5.
#include <cmath>

#include <Eigen/Dense>

#include "learning/baselines/clustering_method.h"
#include "learning/baselines/kmeans.h"

namespace prec::learning {
namespace {

constexpr int kNewtonIterations = 50;
constexpr double kNewtonTol = 1e-10;

Eigen::Vector3d fitUserWeights(const LabelledSegments& data, const Eigen::MatrixXd& phi,
                               const std::vector<int>& labels, double l2) {
  Eigen::Vector4d theta = Eigen::Vector4d::Zero();
  for (int it = 0; it < kNewtonIterations; ++it) {
    Eigen::Vector4d grad = Eigen::Vector4d::Zero();
    Eigen::Matrix4d hess = Eigen::Matrix4d::Zero();
    for (int m : labels) {
      const double w = data.weight[m];
      if (w <= 0) continue;
      Eigen::Vector4d x;
      x << phi.row(data.segment[m]).transpose(), 1.0;
      const double p = 1.0 / (1.0 + std::exp(-theta.dot(x)));
      grad += w * (p - data.value[m]) * x;
      hess += w * p * (1 - p) * x * x.transpose();
    }
    for (int c = 0; c < 3; ++c) {
      grad[c] += l2 * theta[c];
      hess(c, c) += l2;
    }
    hess(3, 3) += 1e-9;  // keeps the bias solvable when a user's labels are all one value
    const Eigen::Vector4d step = hess.ldlt().solve(grad);
    theta -= step;
    if (step.squaredNorm() < kNewtonTol) break;
  }
  return theta.head<3>();
}

class WKMeansAxis : public ClusteringMethod {
 public:
  WKMeansAxis(double l2, int restarts) : l2_(l2), restarts_(restarts) {}
  std::string name() const override { return "W-K-Means (Axis)"; }
  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, true, name());
    const auto by_user = labelsByUser(*in.data);
    Eigen::MatrixXd w(in.data->num_users, 3);
    for (int u = 0; u < in.data->num_users; ++u)
      w.row(u) = fitUserWeights(*in.data, *in.phi, by_user[u], l2_).transpose();
    return kmeans(w, k, seed, restarts_).labels;
  }

 private:
  double l2_;
  int restarts_;
};

const bool kRegistered =
    registerClusteringMethod("W-K-Means (Axis)", [](const ClusteringConfig& c) {
      return std::make_unique<WKMeansAxis>(c.baselines.logreg_l2, c.baselines.kmeans_restarts);
    });

}  // namespace
}  // namespace prec::learning
