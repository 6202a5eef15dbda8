#include "nn/mlp.h"

#include <algorithm>
#include <random>

#include "nn/blas.h"
#include "nn/gemm.h"
#include "nn/init.h"
#include "nn/layers.h"
#include "util/error.h"

namespace prec::nn {

namespace {
void validate(const MlpConfig& c) {
  if (c.sizes.size() < 2)
    throw Error(msg("mlp sizes: need at least {in, out}, got ", c.sizes.size(), " entries"));
  for (std::size_t i = 0; i < c.sizes.size(); ++i)
    if (c.sizes[i] <= 0) throw Error(msg("mlp sizes[", i, "]: value ", c.sizes[i], " is not > 0"));
  if (!(c.dropout >= 0.0 && c.dropout < 1.0))
    throw Error(msg("mlp dropout: value ", c.dropout, " is not in [0, 1)"));
}
}  // namespace

template <typename S>
void MlpT<S>::layout() {
  validate(config_);
  offsets_.clear();
  Index total = 0;
  for (int l = 0; l < numLayers(); ++l) {
    offsets_.push_back(total);
    total += Index(config_.sizes[l + 1]) * (config_.sizes[l] + 1);
  }
  params_ = VectorT<S>::Zero(total);
  grads_ = VectorT<S>::Zero(total);
  acts_.assign(numLayers(), MatrixT<S>());
  deltas_.assign(numLayers(), MatrixT<S>());
  capacity_ = 0;
  deltaInput_ = false;
}

template <typename S>
MlpT<S>::MlpT(const MlpConfig& config, std::uint64_t seed) : config_(config) {
  warmBlas();  // Eigen products on the net's matrices go to sgemm too, not only nn::gemm
  layout();
  std::mt19937_64 rng(seed);
  for (int l = 0; l < numLayers(); ++l)
    orthogonalInit<S>(weight(l), l + 1 < numLayers() ? config_.hiddenGain : config_.outputGain,
                      rng);
  setDropoutSeed(deriveSeed(seed, 0xD0));
}

template <typename S>
void MlpT<S>::setDropoutSeed(std::uint64_t seed) {
  dropoutRngs_.assign(std::max(0, numLayers() - 1), SplitMix64());
  for (std::size_t l = 0; l < dropoutRngs_.size(); ++l) dropoutRngs_[l].seed(deriveSeed(seed, l));
}

template <typename S>
Index MlpT<S>::macsPerSample() const {
  Index macs = 0;
  for (int l = 0; l < numLayers(); ++l) macs += Index(config_.sizes[l]) * config_.sizes[l + 1];
  return macs;
}

template <typename S>
Eigen::Map<MatrixT<S>> MlpT<S>::weight(int l) {
  return {params_.data() + offsets_[l], config_.sizes[l + 1], config_.sizes[l]};
}
template <typename S>
Eigen::Map<VectorT<S>> MlpT<S>::bias(int l) {
  return {params_.data() + offsets_[l] + Index(config_.sizes[l + 1]) * config_.sizes[l],
          config_.sizes[l + 1]};
}
template <typename S>
Eigen::Map<const MatrixT<S>> MlpT<S>::weight(int l) const {
  return {params_.data() + offsets_[l], config_.sizes[l + 1], config_.sizes[l]};
}
template <typename S>
Eigen::Map<const VectorT<S>> MlpT<S>::bias(int l) const {
  return {params_.data() + offsets_[l] + Index(config_.sizes[l + 1]) * config_.sizes[l],
          config_.sizes[l + 1]};
}

template <typename S>
void MlpT<S>::reserve(Index batch, bool inputGrad) {
  reserveWork(batch, inputGrad, true);
}

template <typename S>
void MlpT<S>::reserveWork(Index batch, bool inputGrad, bool inputCopy) {
  if (batch > capacity_) {
    // setZero touches the pages now, so the first training step is not the slow one.
    capacity_ = batch;
    for (int l = 0; l < numLayers(); ++l) {
      acts_[l].setZero(config_.sizes[l + 1], capacity_);
      if (l > 0 || deltaInput_) deltas_[l].setZero(config_.sizes[l], capacity_);
    }
  }
  // The input copy only for forward(): forwardNoCopy reads the caller's storage.
  if ((inputCopy || input_.size() > 0) && input_.cols() < capacity_)
    input_.setZero(inputDim(), capacity_);
  if (inputGrad && !deltaInput_) {
    deltaInput_ = true;
    deltas_[0].setZero(inputDim(), capacity_);
  }
}

template <typename S>
ConstRefT<S> MlpT<S>::forward(const ConstRefT<S>& x, bool training) {
  if (x.rows() != inputDim())
    throw Error(msg("mlp forward: input has ", x.rows(), " rows, the network takes ", inputDim()));
  const Index n = x.cols();
  reserve(n);
  batch_ = n;
  input_.leftCols(n) = x;
  inputData_ = input_.data();
  inputLd_ = input_.outerStride();
  return run(training);
}

template <typename S>
ConstRefT<S> MlpT<S>::forwardNoCopy(const ConstRefT<S>& x, bool training) {
  if (x.rows() != inputDim())
    throw Error(msg("mlp forward: input has ", x.rows(), " rows, the network takes ", inputDim()));
  const Index n = x.cols();
  reserveWork(n, false, false);
  batch_ = n;
  inputData_ = x.data();
  inputLd_ = std::max<Index>(x.outerStride(), x.rows());
  return run(training);
}

template <typename S>
ConstRefT<S> MlpT<S>::run(bool training) {
  const Index n = batch_;
  const bool drop = training && config_.dropout > 0.0;
  dropoutScale_ = S(1);
  // Depth-first over column chunks: a chunk's activations are still in cache when the
  // epilogue and the next layer read them. Each hidden layer has its own dropout stream,
  // advancing column by column, so the masks do not depend on the chunk size.
  for (Index c0 = 0; c0 < n; c0 += chunk_) {
    const Index nc = std::min(chunk_, n - c0);
    for (int l = 0; l < numLayers(); ++l) {
      const ConstRefT<S> prev =
          l == 0 ? ConstRefT<S>(inputCols(c0, nc)) : ConstRefT<S>(acts_[l - 1].middleCols(c0, nc));
      auto Y = acts_[l].middleCols(c0, nc);
      if (l + 1 < numLayers()) {
        gemm<S>(weight(l), false, prev, false, Y);
        dropoutScale_ = biasReluDropout<S>(bias(l), Y, drop ? config_.dropout : 0.0,
                                           drop ? &dropoutRngs_[l] : nullptr);
      } else {
        linearForward<S>(weight(l), bias(l), prev, Y);
      }
    }
  }
  return acts_.back().leftCols(n);
}

template <typename S>
ConstRefT<S> MlpT<S>::backward(const ConstRefT<S>& dOut, bool inputGrad, bool accumulate) {
  const Index n = batch_;
  if (dOut.rows() != outputDim() || dOut.cols() != n)
    throw Error(msg("mlp backward: dOut is ", dOut.rows(), "x", dOut.cols(),
                    ", the last forward produced ", outputDim(), "x", n));
  if (inputGrad) reserve(n, true);
  using CMap = Eigen::Map<const MatrixT<S>, 0, Eigen::OuterStride<>>;
  for (Index c0 = 0; c0 < n; c0 += chunk_) {
    const Index nc = std::min(chunk_, n - c0);
    const bool add = accumulate || c0 > 0;  // later chunks add to the first chunk's gradients
    const S* cur = dOut.data() + c0 * dOut.outerStride();
    Index ld = dOut.outerStride();
    for (int l = numLayers() - 1; l >= 0; --l) {
      const CMap dY(cur, config_.sizes[l + 1], nc, Eigen::OuterStride<>(ld));
      const ConstRefT<S> X =
          l == 0 ? ConstRefT<S>(inputCols(c0, nc)) : ConstRefT<S>(acts_[l - 1].middleCols(c0, nc));
      Eigen::Map<MatrixT<S>> gW(grads_.data() + offsets_[l], config_.sizes[l + 1],
                                config_.sizes[l]);
      Eigen::Map<VectorT<S>> gb(gW.data() + gW.size(), config_.sizes[l + 1]);
      const bool needDx = l > 0 || inputGrad;
      RefT<S> dX = deltas_[l].middleCols(needDx ? c0 : 0, needDx ? nc : 0);
      // A hidden layer's bias gradient was summed by the masking pass of the layer above.
      const bool biasDone = l + 1 < numLayers();
      linearBackward<S>(weight(l), X, dY, gW, gb, needDx ? &dX : nullptr, add, biasDone);
      if (!needDx) break;
      if (l > 0) {
        Eigen::Map<VectorT<S>> gbBelow(
            grads_.data() + offsets_[l - 1] + Index(config_.sizes[l]) * config_.sizes[l - 1],
            config_.sizes[l]);
        VecRefT<S> gbRef(gbBelow);
        reluDropoutBackward<S>(acts_[l - 1].middleCols(c0, nc), dX, dropoutScale_, &gbRef, add);
      }
      cur = dX.data();
      ld = deltas_[l].outerStride();
    }
  }
  if (!inputGrad) return deltas_.back().leftCols(0);
  return deltas_[0].leftCols(n);
}

template <typename S>
void MlpT<S>::write(ByteWriter& out) const {
  out.pod<std::uint32_t>(static_cast<std::uint32_t>(config_.sizes.size()));
  for (int s : config_.sizes) out.pod<std::int32_t>(s);
  out.pod<double>(config_.dropout);
  out.pod<double>(config_.hiddenGain);
  out.pod<double>(config_.outputGain);
  out.pod<std::uint64_t>(static_cast<std::uint64_t>(params_.size()));
  const Eigen::VectorXf p = params_.template cast<float>();
  out.raw(p.data(), sizeof(float) * p.size());
}

template <typename S>
MlpT<S> MlpT<S>::read(ByteReader& in) {
  MlpT<S> net;
  const auto count = in.pod<std::uint32_t>("mlp layer count");
  if (count < 2 || count > 64)
    throw Error(msg(in.source(), ": mlp layer count ", count, " is not in [2, 64]"));
  for (std::uint32_t i = 0; i < count; ++i)
    net.config_.sizes.push_back(in.pod<std::int32_t>("mlp sizes"));
  net.config_.dropout = in.pod<double>("mlp dropout");
  net.config_.hiddenGain = in.pod<double>("mlp hidden gain");
  net.config_.outputGain = in.pod<double>("mlp output gain");
  try {
    net.layout();
  } catch (const Error& e) {
    throw Error(msg(in.source(), ": ", e.what()));
  }
  const auto n = in.pod<std::uint64_t>("mlp parameter count");
  if (n != static_cast<std::uint64_t>(net.params_.size()))
    throw Error(msg(in.source(), ": mlp parameter count ", n, " does not match its sizes (",
                    net.params_.size(), ")"));
  Eigen::VectorXf p(net.params_.size());
  in.raw(p.data(), sizeof(float) * p.size(), "mlp parameters");
  net.params_ = p.cast<S>();
  return net;
}

template <typename S>
void MlpT<S>::save(const std::string& path) const {
  saveObject(*this, path, "mlp");
}

template <typename S>
MlpT<S> MlpT<S>::load(const std::string& path) {
  return loadObject<MlpT<S>>(path, "mlp");
}

template class MlpT<float>;
template class MlpT<double>;

}  // namespace prec::nn
