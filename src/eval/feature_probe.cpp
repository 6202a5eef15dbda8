#include "eval/feature_probe.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "learning/labelled_segments.h"
#include "learning/spr_features.h"
#include "users/spread.h"
#include "util/error.h"

namespace prec::eval {

Eigen::MatrixXd segmentMeanInputs(const data::Pool& pool, InputStatistics statistics) {
  const int dim = pool.obs_dim + pool.act_dim, t_len = pool.segment_length;
  const int blocks = statistics == InputStatistics::kMeans             ? 1
                     : statistics == InputStatistics::kMeansAndSquares ? 2
                                                                       : 3;
  const auto s_count = static_cast<Eigen::Index>(pool.segment_starts.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(s_count, blocks * dim);
  Eigen::VectorXd step(dim), previous(dim);
  for (Eigen::Index s = 0; s < s_count; ++s) {
    const auto start = static_cast<std::size_t>(pool.segment_starts[std::size_t(s)]);
    if (start + std::size_t(t_len) > pool.size())
      throw Error(msg("feature probe: segment ", s, " (start ", start, ") runs past the pool's ",
                      pool.size(), " transitions"));
    for (int t = 0; t < t_len; ++t) {
      const float* o = pool.obs(start + std::size_t(t));
      const float* a = pool.act(start + std::size_t(t));
      for (int c = 0; c < pool.obs_dim; ++c) step(c) = o[c];
      for (int c = 0; c < pool.act_dim; ++c) step(pool.obs_dim + c) = a[c];
      out.row(s).head(dim) += step.transpose() / double(t_len);
      if (blocks >= 2)
        out.row(s).segment(dim, dim) += step.array().square().matrix().transpose() / double(t_len);
      if (blocks == 3 && t > 0)
        out.row(s).tail(dim) +=
            (step - previous).array().square().matrix().transpose() / double(t_len - 1);
      previous = step;
    }
  }
  return out;
}

std::vector<double> ridgeHeldOutR2(const Eigen::MatrixXd& x_fit, const Eigen::MatrixXd& y_fit,
                                   const Eigen::MatrixXd& x_check, const Eigen::MatrixXd& y_check,
                                   double ridge) {
  if (!(ridge >= 0)) throw Error(msg("feature probe: ridge ", ridge, " must be >= 0"));
  if (x_fit.rows() != y_fit.rows() || x_check.rows() != y_check.rows() ||
      x_fit.cols() != x_check.cols() || y_fit.cols() != y_check.cols())
    throw Error(msg("feature probe: shapes disagree: x_fit ", x_fit.rows(), "x", x_fit.cols(),
                    ", y_fit ", y_fit.rows(), "x", y_fit.cols(), ", x_check ", x_check.rows(), "x",
                    x_check.cols(), ", y_check ", y_check.rows(), "x", y_check.cols()));
  if (x_fit.rows() < 2 || x_check.rows() < 2)
    throw Error(msg("feature probe: fit rows ", x_fit.rows(), " and check rows ", x_check.rows(),
                    ": each needs at least 2"));
  const Eigen::RowVectorXd mean = x_fit.colwise().mean();
  Eigen::RowVectorXd inv_std =
      ((x_fit.rowwise() - mean).array().square().colwise().mean()).sqrt().matrix();
  for (Eigen::Index c = 0; c < inv_std.size(); ++c)
    inv_std(c) = inv_std(c) > 1e-12 ? 1.0 / inv_std(c) : 0.0;  // a constant column carries nothing
  const auto z = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
    return (x.rowwise() - mean).array().rowwise() * inv_std.array();
  };
  const Eigen::MatrixXd zf = z(x_fit), zc = z(x_check);
  // Centred features, so the intercept is the fit rows' mean of y and only slopes are penalised.
  const Eigen::RowVectorXd y_mean = y_fit.colwise().mean();
  Eigen::MatrixXd gram = zf.transpose() * zf;
  gram.diagonal().array() += ridge;
  const Eigen::MatrixXd slopes = gram.ldlt().solve(zf.transpose() * (y_fit.rowwise() - y_mean));
  const Eigen::MatrixXd predicted = (zc * slopes).rowwise() + y_mean;
  std::vector<double> r2(std::size_t(y_check.cols()));
  for (Eigen::Index j = 0; j < y_check.cols(); ++j) {
    const double sse = (y_check.col(j) - predicted.col(j)).squaredNorm();
    const double sst = (y_check.col(j).array() - y_check.col(j).mean()).square().sum();
    r2[std::size_t(j)] = sst > 0 ? 1.0 - sse / sst : 0.0;
  }
  return r2;
}

namespace {

std::array<double, 3> asArray(const std::vector<double>& v) {
  return {v.at(0), v.at(1), v.at(2)};
}

}  // namespace

DescriptorProbe probeDescriptors(const data::Pool& pool, learning::Encoder& encoder,
                                 const users::DescriptorConfig& descriptors, std::uint64_t seed,
                                 double ridge) {
  const users::SegmentHalves halves = users::splitSegmentsByEpisode(pool, seed);
  const learning::SprTransitions transitions = learning::poolTransitions(pool);
  struct Side {
    Eigen::MatrixXd phi, spr, inputs, moments, both, differences, everything;
  };
  const auto side = [&](const data::Pool& half) {
    Side s{users::describePool(half, descriptors),
           learning::segmentMeans(
               learning::buildFeatureCache(encoder, transitions.states, transitions.actions,
                                           half.segment_starts, half.segment_length)
                   .features,
               half.segment_length),
           segmentMeanInputs(half, InputStatistics::kMeans),
           segmentMeanInputs(half, InputStatistics::kMeansAndSquares),
           {},
           segmentMeanInputs(half, InputStatistics::kSquaresAndDifferences),
           {}};
    s.both.resize(s.spr.rows(), s.spr.cols() + s.moments.cols());
    s.both << s.spr, s.moments;
    s.everything.resize(s.spr.rows(), s.spr.cols() + s.differences.cols());
    s.everything << s.spr, s.differences;
    return s;
  };
  const Side fit = side(halves.fit), check = side(halves.check);
  DescriptorProbe p;
  p.env = pool.env;
  p.descriptors = descriptors.names;
  p.fit_segments = static_cast<int>(fit.phi.rows());
  p.check_segments = static_cast<int>(check.phi.rows());
  p.seed = seed;
  p.ridge = ridge;
  p.spr = asArray(ridgeHeldOutR2(fit.spr, fit.phi, check.spr, check.phi, ridge));
  p.inputs = asArray(ridgeHeldOutR2(fit.inputs, fit.phi, check.inputs, check.phi, ridge));
  p.input_moments = asArray(ridgeHeldOutR2(fit.moments, fit.phi, check.moments, check.phi, ridge));
  p.spr_and_moments = asArray(ridgeHeldOutR2(fit.both, fit.phi, check.both, check.phi, ridge));
  p.step_differences =
      asArray(ridgeHeldOutR2(fit.differences, fit.phi, check.differences, check.phi, ridge));
  p.everything =
      asArray(ridgeHeldOutR2(fit.everything, fit.phi, check.everything, check.phi, ridge));
  return p;
}

std::string formatProbe(const DescriptorProbe& p) {
  std::ostringstream o;
  o << "held-out R^2 of phi, " << p.env << ": ridge " << p.ridge << " on z-scored segment means, "
    << p.fit_segments << " fit / " << p.check_segments << " check segments (split by episode, seed "
    << p.seed << ")\n\n"
    << "| descriptor | SPR features | (s, a) | (s, a) and squares | SPR, (s, a) and squares | "
       "(s, a), squares and squared step differences | all |\n"
    << "|---|---|---|---|---|---|---|\n";
  char line[200];
  for (int c = 0; c < 3; ++c) {
    std::snprintf(line, sizeof line, "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
                  p.descriptors[c].c_str(), p.spr[c], p.inputs[c], p.input_moments[c],
                  p.spr_and_moments[c], p.step_differences[c], p.everything[c]);
    o << line;
  }
  return o.str();
}

}  // namespace prec::eval
