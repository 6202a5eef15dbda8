#include "deploy/assignment.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include <Eigen/Eigenvalues>

#include "nn/losses.h"
#include "util/error.h"

namespace prec::deploy {

namespace {

constexpr double kGainTolerance = 1e-12;  // nats

learning::RewardHeads frozenHeads(const std::vector<nn::Ensemble>& heads, int feature_dim) {
  if (heads.empty()) throw Error("cluster assigner: heads: none given (need K >= 1)");
  const nn::MlpConfig& shape = heads.front().config();
  if (shape.sizes.front() != feature_dim)
    throw Error(msg("cluster assigner: heads take ", shape.sizes.front(),
                    " features, the pool's features have ", feature_dim));
  learning::RewardHeadConfig config;
  config.ensemble = heads.front().size();
  config.hidden.assign(shape.sizes.begin() + 1, shape.sizes.end() - 1);
  config.dropout = shape.dropout;
  learning::RewardHeads out(config, feature_dim, static_cast<int>(heads.size()), 0);
  for (std::size_t k = 0; k < heads.size(); ++k) {
    if (heads[k].size() != config.ensemble || heads[k].config().sizes != shape.sizes)
      throw Error(msg("cluster assigner: heads[", k, "] differs in shape from heads[0]"));
    out.head(static_cast<int>(k)) = heads[k];
  }
  return out;
}

// The segments' features as a LabelledSegments of one user (no labels yet).
learning::LabelledSegments segmentsOf(const learning::FeatureCache& pool,
                                      const std::vector<std::int64_t>& rows) {
  learning::LabelledSegments d;
  d.num_users = 1;
  d.segment_length = pool.segmentLength;
  const int t = pool.segmentLength;
  d.features.resize(pool.features.rows(), static_cast<nn::Index>(rows.size()) * t);
  for (std::size_t s = 0; s < rows.size(); ++s)
    d.features.middleCols(static_cast<nn::Index>(s) * t, t) =
        pool.features.middleCols(rows[s] * t, t);
  return d;
}

}  // namespace

double entropy(const Eigen::VectorXd& p) {
  double h = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i)
    if (p[i] > 0) h -= p[i] * std::log(p[i]);
  return h;
}

ClusterAssigner::ClusterAssigner(const std::vector<nn::Ensemble>& heads,
                                 learning::FeatureCache pool)
    : heads_(frozenHeads(heads, static_cast<int>(pool.features.rows()))), pool_(std::move(pool)) {
  if (pool_.segmentLength < 1 || pool_.numSegments() < 1)
    throw Error(msg("cluster assigner: pool features hold ", pool_.numSegments(),
                    " segments of length ", pool_.segmentLength));
  std::vector<std::int64_t> all(pool_.numSegments());
  std::iota(all.begin(), all.end(), 0);
  const Eigen::MatrixXd scores = heads_.segmentScores(segmentsOf(pool_, all));  // (K*E) x S
  const int k_count = numClusters(), e_count = heads_.ensembleSize();
  log_p_good_.resize(k_count, numSegments());
  log_p_bad_.resize(k_count, numSegments());
  for (int k = 0; k < k_count; ++k)
    for (int s = 0; s < numSegments(); ++s) {
      double good = 0, bad = 0;
      for (int e = 0; e < e_count; ++e) {
        good += nn::bceLogLikelihood<double>(scores(k * e_count + e, s), 1.0);
        bad += nn::bceLogLikelihood<double>(scores(k * e_count + e, s), 0.0);
      }
      good /= e_count;
      bad /= e_count;
      const double norm = std::log(std::exp(good) + std::exp(bad));  // both <= 0: no overflow
      log_p_good_(k, s) = good - norm;
      log_p_bad_(k, s) = bad - norm;
    }
}

NewUserAssignment ClusterAssigner::assign(const UserLabels& labels, int min_labels, int suggest) {
  if (labels.segment.size() != labels.value.size())
    throw Error(
        msg("labels: ", labels.segment.size(), " segments but ", labels.value.size(), " values"));
  const int n = static_cast<int>(labels.value.size());
  if (n < min_labels) throw Error(msg("labels: ", n, ", needs at least ", min_labels));
  if (n == 0) throw Error("labels: 0, needs at least 1");
  // Each distinct segment once; labels point at it.
  std::vector<std::int64_t> rows;
  learning::LabelledSegments data;
  std::vector<int> index_of(numSegments(), -1);
  for (int m = 0; m < n; ++m) {
    const std::int64_t row = labels.segment[m];
    if (row < 0 || row >= numSegments())
      throw Error(msg("labels[", m, "].segment: ", row, " is not in [0, ", numSegments(), ")"));
    const float v = labels.value[m];
    if (!(v == 0.0f || v == 0.5f || v == 1.0f))
      throw Error(msg("labels[", m, "].value: ", v, " is not 0, 0.5 or 1"));
    if (index_of[row] < 0) {
      index_of[row] = static_cast<int>(rows.size());
      rows.push_back(row);
    }
  }
  data = segmentsOf(pool_, rows);
  for (int m = 0; m < n; ++m) {
    data.user.push_back(0);
    data.segment.push_back(index_of[labels.segment[m]]);
    data.value.push_back(labels.value[m]);
    data.weight.push_back(1.0f);
  }
  NewUserAssignment out;
  out.e_step = learning::assignNewUser(heads_, data);
  out.confidence = out.e_step.gamma.maxCoeff();
  out.labels_used = n;
  if (suggest > 0) out.suggested = suggestSegments(out.e_step.gamma, labels.segment, suggest);
  return out;
}

std::vector<std::int64_t> ClusterAssigner::suggestSegments(
    const Eigen::VectorXd& gamma, const std::vector<std::int64_t>& labelled, int count) const {
  if (gamma.size() != numClusters())
    throw Error(msg("gamma: ", gamma.size(), " entries, expected K = ", numClusters()));
  const std::set<std::int64_t> seen(labelled.begin(), labelled.end());
  const double h0 = entropy(gamma);
  std::vector<std::pair<double, std::int64_t>> gain;  // (-IG, row): sorts best first
  for (int s = 0; s < numSegments(); ++s) {
    if (seen.count(s)) continue;
    double expected_h = 0;
    for (const Eigen::MatrixXd* log_p : {&log_p_good_, &log_p_bad_}) {
      const Eigen::VectorXd joint = gamma.array() * log_p->col(s).array().exp();
      const double p_y = joint.sum();
      if (p_y > 0) expected_h += p_y * entropy(joint / p_y);
    }
    // Rounding leaves gains of ~1e-16 where the heads agree: those count as ties.
    const double ig = h0 - expected_h;
    gain.emplace_back(ig > kGainTolerance ? -ig : 0.0, s);
  }
  const std::size_t keep = std::min<std::size_t>(gain.size(), std::max(count, 0));
  std::partial_sort(gain.begin(), gain.begin() + keep, gain.end());
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < keep; ++i) out.push_back(gain[i].second);
  return out;
}

Eigen::MatrixXd embedUsers(const Eigen::MatrixXd& log_lik) {
  const Eigen::Index n = log_lik.rows(), k = log_lik.cols();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, 2);
  if (n == 0 || k < 2) return out;
  Eigen::MatrixXd gamma =
      learning::responsibilities(log_lik, learning::uniformLogPrior(static_cast<int>(k)));
  const Eigen::RowVectorXd mean = gamma.colwise().mean();
  gamma.rowwise() -= mean;
  const Eigen::MatrixXd cov = gamma.transpose() * gamma / std::max<Eigen::Index>(n - 1, 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);  // ascending eigenvalues
  for (int axis = 0; axis < 2 && axis < k; ++axis) {
    Eigen::VectorXd v = eig.eigenvectors().col(k - 1 - axis);
    Eigen::Index arg = 0;
    v.cwiseAbs().maxCoeff(&arg);
    if (v[arg] < 0) v = -v;
    out.col(axis) = gamma * v;
  }
  return out;
}

Eigen::Vector2d simplexPoint(double w0, double w1, double w2) {
  const double sum = w0 + w1 + w2;
  if (!(sum > 0) || w0 < 0 || w1 < 0 || w2 < 0)
    throw Error(msg("simplex weights: (", w0, ", ", w1, ", ", w2, ") are not on the simplex"));
  // Corners: w0 -> (0, 0), w1 -> (1, 0), w2 -> (1/2, sqrt(3)/2).
  return Eigen::Vector2d((w1 + 0.5 * w2) / sum, (std::sqrt(3.0) / 2.0) * w2 / sum);
}

}  // namespace prec::deploy
