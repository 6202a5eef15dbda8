#include "learning/baselines/user_features.h"

#include <cmath>

namespace prec::learning {

GoodBadMeans goodBadMeans(const LabelledSegments& data, const Eigen::MatrixXd& segment_rows) {
  const int n = data.num_users;
  const Eigen::Index d = segment_rows.cols();
  GoodBadMeans out{Eigen::MatrixXd::Zero(n, d), Eigen::MatrixXd::Zero(n, d)};
  Eigen::VectorXd n_good = Eigen::VectorXd::Zero(n), n_bad = Eigen::VectorXd::Zero(n);
  Eigen::RowVectorXd all = Eigen::RowVectorXd::Zero(d);
  int n_all = 0;
  for (int m = 0; m < data.numLabels(); ++m) {
    if (data.weight[m] <= 0.0f) continue;
    const int u = data.user[m];
    const auto row = segment_rows.row(data.segment[m]);
    all += row;
    ++n_all;
    if (data.value[m] == 1.0f) {
      out.good.row(u) += row;
      n_good[u] += 1;
    } else if (data.value[m] == 0.0f) {
      out.bad.row(u) += row;
      n_bad[u] += 1;
    }
  }
  if (n_all > 0) all /= n_all;
  for (int u = 0; u < n; ++u) {
    out.good.row(u) = n_good[u] > 0 ? Eigen::RowVectorXd(out.good.row(u) / n_good[u]) : all;
    out.bad.row(u) = n_bad[u] > 0 ? Eigen::RowVectorXd(out.bad.row(u) / n_bad[u]) : all;
  }
  return out;
}

Eigen::MatrixXd standardizeColumns(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd out = x.rowwise() - x.colwise().mean();
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    const double sd = std::sqrt(out.col(c).squaredNorm() / std::max<Eigen::Index>(1, x.rows()));
    if (sd > 1e-12)
      out.col(c) /= sd;
    else
      out.col(c).setZero();
  }
  return out;
}

}  // namespace prec::learning
