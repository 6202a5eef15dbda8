// PREC+ behind the clustering interface (prec_plus.h): fitPrec, PREC's own fit, run with
// PREC+'s initial assignment and head settings, `restarts` times, keeping the fit with the
// highest final leaky ELBO.
#include "learning/prec_plus.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "learning/baselines/clustering_method.h"
#include "learning/baselines/kmeans.h"
#include "learning/baselines/user_features.h"
#include "learning/elbo_log_json.h"
#include "learning/prec_fit.h"
#include "nn/rng.h"
#include "util/error.h"

namespace prec::learning {
namespace {

// The three values of the key `features`, as the errors list them.
std::string featureValues() {
  return msg(kSprFeatures, ", ", kSprAndInputMoments, " or ", kSprAndInputMomentsAndDifferences);
}

}  // namespace

PrecPlusConfig precPlusConfigFrom(const ConfigSection& section) {
  PrecPlusConfig c;
  c.init = section.get<std::string>("init");
  c.init_l2 = section.get<double>("init_l2");
  c.lr = section.get<double>("lr");
  c.batch = section.get<int>("batch");
  c.restarts = section.get<int>("restarts");
  c.features = section.get<std::string>("features");
  section.rejectUnknown();
  if (c.features != kSprFeatures && c.features != kSprAndInputMoments &&
      c.features != kSprAndInputMomentsAndDifferences)
    section.fail("features", "is not " + featureValues());
  if (c.init == "PREC" || c.init == "PREC+")
    section.fail("init", "cannot initialise PREC+ (name linear-fit or a baseline)");
  if (!(c.init_l2 > 0)) section.fail("init_l2", "is not > 0");
  if (!(c.lr > 0)) section.fail("lr", "is not > 0");
  if (c.restarts < 1) section.fail("restarts", "is not >= 1");
  return c;
}

namespace {

constexpr int kNewtonIterations = 50;
constexpr double kNewtonTol = 1e-10;
// Restart r > 0 runs from nn::deriveSeed(seed, kStreamRestart + r); restart 0 from the run's
// seed itself, so one restart is exactly one fitPrec.
constexpr std::uint64_t kStreamRestart = 2000;

// theta = (w, b) of one user: Newton's method on the convex weighted BCE + (l2 / 2) |w|^2.
Eigen::VectorXd fitOneUser(const LabelledSegments& data, const Eigen::MatrixXd& x,
                           const std::vector<int>& labels, double l2) {
  const Eigen::Index d = x.cols();
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(d + 1);
  Eigen::VectorXd xm(d + 1);
  for (int it = 0; it < kNewtonIterations; ++it) {
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(d + 1);
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(d + 1, d + 1);
    for (int m : labels) {
      const double wt = data.weight[m];
      if (wt <= 0) continue;
      xm << x.row(data.segment[m]).transpose(), 1.0;
      const double p = 1.0 / (1.0 + std::exp(-theta.dot(xm)));
      grad += wt * (p - data.value[m]) * xm;
      hess.selfadjointView<Eigen::Lower>().rankUpdate(xm, wt * p * (1 - p));
    }
    hess.triangularView<Eigen::StrictlyUpper>() = hess.transpose();
    grad.head(d) += l2 * theta.head(d);
    hess.diagonal().head(d).array() += l2;
    hess(d, d) += 1e-9;  // keeps the bias solvable when a user's labels are all one value
    const Eigen::VectorXd step = hess.ldlt().solve(grad);
    theta -= step;
    if (step.squaredNorm() < kNewtonTol) break;
  }
  return theta;
}

// The initial assignment as a clustering method, so fitPrec takes it like em.init's.
class LinearFitInit : public ClusteringMethod {
 public:
  LinearFitInit(double l2, int kmeans_restarts) : l2_(l2), kmeans_restarts_(kmeans_restarts) {}
  std::string name() const override { return kLinearFitInit; }
  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, false, name());
    return linearFitAssignment(*in.data, k, l2_, seed, kmeans_restarts_);
  }

 private:
  double l2_;
  int kmeans_restarts_;
};

class PrecPlusClustering : public ClusteringMethod {
 public:
  explicit PrecPlusClustering(const ClusteringConfig& config) : config_(config) {
    if (!config.prec_plus) throw Error("PREC+: the run config has no prec_plus: section");
    plus_ = *config.prec_plus;
    heads_ = config.reward_heads;
    heads_.lr = plus_.lr;
    heads_.batch = plus_.batch;
  }
  std::string name() const override { return "PREC+"; }

  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, false, name());
    std::unique_ptr<ClusteringMethod> init =
        plus_.init == kLinearFitInit
            ? std::make_unique<LinearFitInit>(plus_.init_l2, config_.baselines.kmeans_restarts)
            : makeClusteringMethod(plus_.init, config_);
    const LabelledSegments* data = in.data;
    LabelledSegments extended;
    if (plus_.features != kSprFeatures) {  // spr reads the segments as they are, uncopied
      extended = precPlusInput(*in.data, plus_.features);
      data = &extended;
    }
    restart_elbo_.clear();
    double best = -std::numeric_limits<double>::infinity();
    for (int r = 0; r < plus_.restarts; ++r) {
      const std::uint64_t run_seed =
          r == 0 ? seed : nn::deriveSeed(seed, kStreamRestart + static_cast<std::uint64_t>(r));
      PrecFit fit = fitPrec(*data, k, run_seed, heads_, config_.em, *init);
      const double elbo = fit.em.elbo_log.back().elbo;  // the final E-step's F_nu
      restart_elbo_.push_back(elbo);
      if (elbo > best) {  // ties keep the earlier restart
        best = elbo;
        chosen_ = r;
        z0_ = std::move(fit.z0);
        z_ = std::move(fit.em.z);
        log_ = std::move(fit.em.elbo_log);
        log_lik_ = std::move(fit.em.log_lik);
      }
    }
    return z_;
  }

  // PREC's diagnostics (ELBO log, final log L_ik) of the chosen fit, with its initial
  // assignment and every restart's final F_nu.
  std::string diagnosticsJson() const override {
    nlohmann::ordered_json j = emDiagnosticsJson(log_, log_lik_);
    j["initial_z"] = z0_;
    j["restart_final_elbo"] = restart_elbo_;
    j["chosen_restart"] = chosen_;
    return j.dump();
  }

 private:
  ClusteringConfig config_;
  PrecPlusConfig plus_;
  RewardHeadConfig heads_;
  std::vector<double> restart_elbo_;
  int chosen_ = 0;
  std::vector<int> z0_, z_;
  std::vector<ElboRecord> log_;
  Eigen::MatrixXd log_lik_;
};

const bool kRegistered = registerClusteringMethod(
    "PREC+", [](const ClusteringConfig& c) { return std::make_unique<PrecPlusClustering>(c); });

}  // namespace

LabelledSegments withInputMoments(const LabelledSegments& data, bool step_differences) {
  validate(data);
  if (data.inputs.size() == 0)
    throw Error(msg("PREC+ features: ",
                    step_differences ? kSprAndInputMomentsAndDifferences : kSprAndInputMoments,
                    " needs each step's (s, a) (labelledSegmentsFrom fills them)"));
  // Rows, not columns, so standardizeColumns would need two transposes of a (obs + act) x S*T
  // matrix; its divide also differs from this multiply by an ulp, which would move the stored
  // moments runs.
  const Eigen::MatrixXd x = data.inputs.cast<double>();
  const Eigen::VectorXd mean = x.rowwise().mean();
  Eigen::VectorXd inv_std = (x.colwise() - mean).array().square().rowwise().mean().sqrt();
  for (Eigen::Index r = 0; r < inv_std.size(); ++r)
    inv_std(r) = inv_std(r) > 1e-12 ? 1.0 / inv_std(r) : 0.0;
  const nn::Matrix z = ((x.colwise() - mean).array().colwise() * inv_std.array()).cast<float>();
  LabelledSegments out = data;
  out.inputs.resize(0, 0);
  if (!step_differences) {
    out.features.resize(data.features.rows() + 2 * z.rows(), data.features.cols());
    out.features << data.features, z, z.array().square().matrix();
    return out;
  }
  nn::Matrix differences = nn::Matrix::Zero(z.rows(), z.cols());
  const int t_len = data.segment_length;
  for (Eigen::Index c = 0; c < z.cols(); ++c)
    if (c % t_len != 0) differences.col(c) = (z.col(c) - z.col(c - 1)).array().square().matrix();
  out.features.resize(data.features.rows() + 3 * z.rows(), data.features.cols());
  out.features << data.features, z, z.array().square().matrix(), differences;
  return out;
}

LabelledSegments precPlusInput(const LabelledSegments& data, const std::string& features) {
  if (features == kSprFeatures) return data;
  if (features == kSprAndInputMoments) return withInputMoments(data, false);
  if (features == kSprAndInputMomentsAndDifferences) return withInputMoments(data, true);
  throw Error(msg("PREC+ features: ", features, " is not ", featureValues()));
}

Eigen::MatrixXd linearFitWeights(const LabelledSegments& data, double l2) {
  validate(data);
  const Eigen::MatrixXd x = standardizeColumns(segmentMeanFeatures(data));
  const auto by_user = labelsByUser(data);
  Eigen::MatrixXd w(data.num_users, x.cols());
  for (int u = 0; u < data.num_users; ++u)
    w.row(u) = fitOneUser(data, x, by_user[u], l2).head(x.cols()).transpose();
  return w;
}

std::vector<int> linearFitAssignment(const LabelledSegments& data, int k, double l2,
                                     std::uint64_t seed, int kmeans_restarts) {
  return kmeans(linearFitWeights(data, l2), k, seed, kmeans_restarts).labels;
}

}  // namespace prec::learning
