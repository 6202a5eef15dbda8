#include "learning/reward_heads.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <type_traits>

#include "learning/segment_aggregation.h"
#include "nn/blas.h"
#include "nn/losses.h"
#include "nn/rng.h"
#include "util/error.h"
#include "util/parallel_for.h"

namespace prec::learning {

namespace {
// Segments per forward/backward pass of the aggregated M-step: 12,800 columns at T = 50, the
// size of a 256-label minibatch of the per-label path, so the workspaces stay that size.
constexpr int kSegmentsPerPass = 256;
// Seed stream of the optional encoder's initialisation and dropout (the heads take 0..K-1).
constexpr std::uint64_t kEncoderInitStream = 0x656e636f646572;  // "encoder"
}  // namespace

RewardHeadConfig rewardHeadConfigFrom(const ConfigSection& section) {
  RewardHeadConfig c;
  c.ensemble = section.get<int>("ensemble");
  c.hidden = section.get<std::vector<int>>("hidden");
  c.dropout = section.get<double>("dropout");
  c.lr = section.get<double>("lr");
  c.weight_decay = section.get<double>("weight_decay");
  c.batch = section.get<int>("batch");
  const std::string aggregate = section.get<std::string>("aggregate");
  section.rejectUnknown();
  if (aggregate == "none")
    c.aggregate = SegmentAggregation::kNone;
  else if (aggregate == "segments")
    c.aggregate = SegmentAggregation::kSegments;
  else
    section.fail("aggregate", "is not one of none, segments");
  if (c.ensemble < 1) throw Error(msg("reward_heads.ensemble: ", c.ensemble, " is not >= 1"));
  if (c.dropout < 0 || c.dropout >= 1)
    throw Error(msg("reward_heads.dropout: ", c.dropout, " is not in [0, 1)"));
  return c;
}

template <typename S>
RewardHeadsT<S>::RewardHeadsT(const RewardHeadConfig& config, int feature_dim, int clusters,
                              std::uint64_t seed)
    : config_(config) {
  if (clusters < 1) throw Error(msg("reward heads: clusters ", clusters, " is not >= 1"));
  nn::AdamWConfig adam;
  adam.lr = config.lr;
  adam.weightDecay = config.weight_decay;
  if (hasEncoder()) {
    nn::MlpConfig shape;
    shape.sizes.push_back(feature_dim);
    for (int h : config.encoder.hidden) shape.sizes.push_back(h);
    shape.sizes.push_back(config.encoder.latent);
    shape.dropout = config.encoder.dropout;
    encoder_ = nn::MlpT<S>(shape, nn::deriveSeed(seed, kEncoderInitStream));
    encoder_optimizer_ = nn::AdamWT<S>(adam, encoder_.numParams());
  }
  nn::MlpConfig mlp;
  mlp.sizes.push_back(hasEncoder() ? config.encoder.latent : feature_dim);
  for (int h : config.hidden) mlp.sizes.push_back(h);
  mlp.sizes.push_back(1);
  mlp.dropout = config.dropout;
  for (int k = 0; k < clusters; ++k) {
    heads_.emplace_back(mlp, config.ensemble, nn::deriveSeed(seed, k));
    for (int e = 0; e < config.ensemble; ++e)
      optimizers_.emplace_back(adam, heads_.back().member(e).numParams());
  }
}

template <typename S>
int RewardHeadsT<S>::inputDim() const {
  if (hasEncoder()) return encoder_.inputDim();
  return heads_.empty() ? 0 : heads_.front().config().sizes.front();
}

template <typename S>
nn::ConstRefT<S> RewardHeadsT<S>::headInput(const nn::ConstRefT<S>& x, bool training) {
  return hasEncoder() ? encoder_.forwardNoCopy(x, training) : x;
}

template <typename S>
void RewardHeadsT<S>::addEncodedGradient(const nn::ConstRefT<S>& dx, bool first) {
  // The encoder's loss is the member mean per cluster, summed over clusters.
  const S scale = S(1) / S(config_.ensemble);
  if (first)
    dEncoded_.noalias() = scale * dx;
  else
    dEncoded_.noalias() += scale * dx;
}

template <typename S>
int RewardHeadsT<S>::memberWorkers() const {
  const int members = numClusters() * config_.ensemble;
  return hasEncoder() ? 1 : std::max(1, std::min(config_.workers, members));
}

template <typename S>
template <typename MemberPass>
void RewardHeadsT<S>::forEachMember(const MemberPass& member, double* sum) {
  const int e_count = config_.ensemble, workers = memberWorkers();
  if (static_cast<int>(scratch_.size()) < workers) scratch_.resize(workers);
  memberLoss_.assign(static_cast<std::size_t>(numClusters()) * e_count, 0.0);
  parallelFor(static_cast<int>(memberLoss_.size()), workers, [&](int i, int worker) {
    memberLoss_[i] = member(i / e_count, i % e_count, scratch_[worker]);
  });
  for (double loss : memberLoss_) *sum += loss;
}

template <typename S>
bool RewardHeadsT<S>::skipsUnweighted(const nn::VectorT<S>& w) const {
  return !hasEncoder() && (w.array() == S(0)).any();
}

template <typename S>
double RewardHeadsT<S>::weightedSegmentsPass(nn::MlpT<S>& net, const nn::ConstRefT<S>& x, int t,
                                             double scale, bool accumulate, MemberScratch& s) {
  s.kept.clear();
  for (nn::Index j = 0; j < s.w.size(); ++j)
    if (s.w[j] != S(0)) s.kept.push_back(static_cast<int>(j));
  // With nothing weighted, one zero-weight segment gives the zero gradient, so the member still
  // takes its step (AdamW's decay and moments move as in the full pass).
  if (s.kept.empty()) s.kept.push_back(0);
  const int n = static_cast<int>(s.kept.size());
  const nn::Index cols = static_cast<nn::Index>(n) * t;
  if (s.x.rows() != x.rows() || s.x.cols() < x.cols()) s.x.resize(x.rows(), x.cols());
  s.wKept.resize(n);
  s.yKept.resize(n);
  for (int i = 0; i < n; ++i) {
    s.x.middleCols(static_cast<nn::Index>(i) * t, t) =
        x.middleCols(static_cast<nn::Index>(s.kept[i]) * t, t);
    s.wKept[i] = s.w[s.kept[i]];
    s.yKept[i] = s.y[s.kept[i]];
  }
  s.score.resize(1, n);
  s.dScore.resize(1, n);
  s.dStep.resize(1, cols);
  nn::segmentMeanForward<S>(net.forwardNoCopy(s.x.leftCols(cols), true), t, s.score);
  const double loss = summedBceWithLogits<S>(s.score, s.wKept, s.yKept, scale, s.dScore);
  nn::segmentMeanBackward<S>(s.dScore, t, s.dStep);
  net.backward(s.dStep, /*inputGrad=*/false, accumulate);
  return loss;
}

template <typename S>
nn::ConstRefT<S> RewardHeadsT<S>::gather(const LabelledSegments& data, const int* segments,
                                         int count) {
  const nn::Index t = data.segment_length, cols = static_cast<nn::Index>(count) * t;
  if (x_.rows() != data.featureDim() || x_.cols() < cols) x_.resize(data.featureDim(), cols);
  for (int j = 0; j < count; ++j)
    x_.middleCols(j * t, t) = data.features.middleCols(segments[j] * t, t).template cast<S>();
  return x_.leftCols(cols);
}

template <typename S>
nn::ConstRefT<S> RewardHeadsT<S>::segmentRange(const LabelledSegments& data, int start, int count) {
  if constexpr (std::is_same_v<S, float>) {
    const nn::Index t = data.segment_length;
    return data.features.middleCols(start * t, static_cast<nn::Index>(count) * t);
  } else {
    batchSegments_.resize(count);
    std::iota(batchSegments_.begin(), batchSegments_.end(), start);
    return gather(data, batchSegments_.data(), count);
  }
}

template <typename S>
double RewardHeadsT<S>::trainEpoch(const LabelledSegments& data, const Eigen::MatrixXd& omega,
                                   std::uint64_t seed) {
  // Several member threads, one BLAS thread each: never two thread pools on the same cores.
  std::optional<nn::ScopedBlasThreads> one_blas_thread;
  if (memberWorkers() > 1) one_blas_thread.emplace(1);
  return config_.aggregate == SegmentAggregation::kSegments ? trainEpochBySegment(data, omega, seed)
                                                            : trainEpochByLabel(data, omega, seed);
}

template <typename S>
double RewardHeadsT<S>::trainEpochByLabel(const LabelledSegments& data,
                                          const Eigen::MatrixXd& omega, std::uint64_t seed) {
  const int k_count = numClusters(), e_count = config_.ensemble, t = data.segment_length;
  if (omega.rows() != data.num_users || omega.cols() != k_count)
    throw Error(msg("M-step: omega is ", omega.rows(), " x ", omega.cols(), ", expected ",
                    data.num_users, " x ", k_count));
  std::vector<int> order;
  for (int m = 0; m < data.numLabels(); ++m)
    if (data.weight[m] > 0) order.push_back(m);
  if (order.empty()) return 0.0;
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  const int n = static_cast<int>(order.size());
  const int batch = config_.batch > 0 ? std::min(config_.batch, n) : n;
  double loss_sum = 0.0;
  int batches = 0;
  for (int start = 0; start < n; start += batch) {
    const int b = std::min(batch, n - start);
    batchSegments_.resize(b);
    y_.resize(b);
    for (int j = 0; j < b; ++j) {
      const int m = order[start + j];
      batchSegments_[j] = data.segment[m];
      y_[j] = static_cast<S>(data.value[m]);
    }
    // One gathered minibatch for all K x E members; the members read it (or its encoding)
    // in place.
    const nn::ConstRefT<S> x = headInput(gather(data, batchSegments_.data(), b), true);
    forEachMember(
        [&](int k, int e, MemberScratch& s) {
          s.w.resize(b);
          for (int j = 0; j < b; ++j) {
            const int m = order[start + j];
            s.w[j] = static_cast<S>(data.weight[m] * omega(data.user[m], k));
          }
          nn::MlpT<S>& net = heads_[k].member(e);
          double loss = 0;
          if (skipsUnweighted(s.w)) {
            s.y = s.w.cwiseProduct(y_);  // the summed form of one label: W = w, Y = w y
            loss = weightedSegmentsPass(net, x, t, 1.0 / b, /*accumulate=*/false, s);
          } else {
            s.score.resize(1, b);
            s.dScore.resize(1, b);
            s.dStep.resize(1, static_cast<nn::Index>(b) * t);
            nn::segmentMeanForward<S>(net.forwardNoCopy(x, true), t, s.score);
            loss = nn::bceWithLogits<S>(s.score, y_, s.w, s.dScore);
            nn::segmentMeanBackward<S>(s.dScore, t, s.dStep);
            const nn::ConstRefT<S> dx = net.backward(s.dStep, hasEncoder());
            if (hasEncoder()) addEncodedGradient(dx, k == 0 && e == 0);
          }
          optimizers_[k * e_count + e].step(net);
          return loss;
        },
        &loss_sum);
    if (hasEncoder()) {
      encoder_.backward(dEncoded_);
      encoder_optimizer_.step(encoder_);
    }
    ++batches;
  }
  return loss_sum / (static_cast<double>(batches) * k_count * e_count);
}

template <typename S>
double RewardHeadsT<S>::trainEpochBySegment(const LabelledSegments& data,
                                            const Eigen::MatrixXd& omega, std::uint64_t seed) {
  const int k_count = numClusters(), e_count = config_.ensemble, t = data.segment_length;
  if (omega.rows() != data.num_users || omega.cols() != k_count)
    throw Error(msg("M-step: omega is ", omega.rows(), " x ", omega.cols(), ", expected ",
                    data.num_users, " x ", k_count));
  const SegmentLabelSums sums = sumLabelsBySegment(data, omega);
  const int a = static_cast<int>(sums.segments.size());
  if (a == 0) return 0.0;
  std::vector<int> order(a);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  const int batch = config_.batch > 0 ? std::min(config_.batch, a) : a;
  double loss_sum = 0.0;
  int batches = 0;
  for (int start = 0; start < a; start += batch) {
    const int b = std::min(batch, a - start);
    // A minibatch of b of the a segments stands for all of them: scaled by a / b, and by
    // 1 / labels as the per-label mean, its expected gradient is the full per-label one.
    const double scale = double(a) / (double(b) * double(sums.labels));
    // The minibatch's gradient is accumulated over passes of at most kSegmentsPerPass
    // segments (bounded workspaces), then every member takes one step.
    for (int p0 = 0; p0 < b; p0 += kSegmentsPerPass) {
      const int pb = std::min(kSegmentsPerPass, b - p0);
      batchSegments_.resize(pb);
      for (int j = 0; j < pb; ++j) batchSegments_[j] = sums.segments[order[start + p0 + j]];
      const nn::ConstRefT<S> x = headInput(gather(data, batchSegments_.data(), pb), true);
      forEachMember(
          [&](int k, int e, MemberScratch& s) {
            s.w.resize(pb);
            s.y.resize(pb);
            for (int j = 0; j < pb; ++j) {
              const int col = order[start + p0 + j];
              s.w[j] = static_cast<S>(sums.weight(k, col));
              s.y[j] = static_cast<S>(sums.target(k, col));
            }
            nn::MlpT<S>& net = heads_[k].member(e);
            if (skipsUnweighted(s.w))
              return weightedSegmentsPass(net, x, t, scale, /*accumulate=*/p0 > 0, s);
            s.score.resize(1, pb);
            s.dScore.resize(1, pb);
            s.dStep.resize(1, static_cast<nn::Index>(pb) * t);
            nn::segmentMeanForward<S>(net.forwardNoCopy(x, true), t, s.score);
            const double loss = summedBceWithLogits<S>(s.score, s.w, s.y, scale, s.dScore);
            nn::segmentMeanBackward<S>(s.dScore, t, s.dStep);
            const nn::ConstRefT<S> dx = net.backward(s.dStep, hasEncoder(), /*accumulate=*/p0 > 0);
            if (hasEncoder()) addEncodedGradient(dx, k == 0 && e == 0);
            return loss;
          },
          &loss_sum);
      if (hasEncoder()) encoder_.backward(dEncoded_, false, /*accumulate=*/p0 > 0);
    }
    for (int k = 0; k < k_count; ++k)
      for (int e = 0; e < e_count; ++e) optimizers_[k * e_count + e].step(heads_[k].member(e));
    if (hasEncoder()) encoder_optimizer_.step(encoder_);
    ++batches;
  }
  return loss_sum / (static_cast<double>(batches) * k_count * e_count);
}

template <typename S>
Eigen::MatrixXd RewardHeadsT<S>::segmentScores(const LabelledSegments& data) {
  const int s_count = data.numSegments(), t = data.segment_length, e_count = config_.ensemble;
  const int chunk = std::max(1, config_.batch > 0 ? config_.batch : 256);
  Eigen::MatrixXd out(numClusters() * e_count, s_count);
  std::optional<nn::ScopedBlasThreads> one_blas_thread;
  if (memberWorkers() > 1) one_blas_thread.emplace(1);
  for (int start = 0; start < s_count; start += chunk) {
    const int b = std::min(chunk, s_count - start);
    const nn::ConstRefT<S> x = headInput(segmentRange(data, start, b), false);
    double unused = 0;
    forEachMember(
        [&](int k, int e, MemberScratch& s) {
          s.score.resize(1, b);
          nn::segmentMeanForward<S>(heads_[k].member(e).forwardNoCopy(x, false), t, s.score);
          out.block(k * e_count + e, start, 1, b) = s.score.template cast<double>();
          return 0.0;
        },
        &unused);
  }
  return out;
}

template <typename S>
Eigen::MatrixXd RewardHeadsT<S>::userLogLikelihood(const LabelledSegments& data) {
  return userLogLikelihoodFromScores(data, segmentScores(data), numClusters(), config_.ensemble);
}

template <typename S>
nn::MatrixT<S> RewardHeadsT<S>::stepRewards(int k, const nn::ConstRefT<S>& features) {
  if (k < 0 || k >= numClusters())
    throw Error(msg("reward heads: cluster ", k, " is not in [0, ", numClusters(), ")"));
  return heads_[k].forward(headInput(features, false), false);
}

template <typename S>
double RewardHeadsT<S>::trainFlopsPerStep() const {
  // Forward W X (2 MACs-worth of FLOPs), backward dW = dY X^T and dX = W^T dY, except the
  // first layer's dX, which the M-step never asks for. Bias/ReLU passes are not counted.
  const nn::MlpT<S>& net = heads_.front().member(0);
  const double macs = static_cast<double>(net.macsPerSample());
  const double first = static_cast<double>(net.config().sizes[0]) * net.config().sizes[1];
  return 2.0 * (3.0 * macs - first);
}

template class RewardHeadsT<float>;
template class RewardHeadsT<double>;

}  // namespace prec::learning
