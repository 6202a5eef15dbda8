#pragma once
// A dense MLP: sizes {in, h1, ..., out}; every hidden layer is dropout(relu(W x + b)), the
// last layer is linear. All parameters live in one flat vector (layer by layer: W column-major,
// then b) and so do the gradients, so the optimiser and save/load see one array.
// The workspaces are sized by the largest batch seen (or reserve()): after that, forward and
// backward allocate nothing.
#include <cstdint>
#include <vector>

#include "nn/rng.h"
#include "nn/serialize.h"
#include "nn/types.h"

namespace prec::nn {

struct MlpConfig {
  std::vector<int> sizes;  // {in, hidden..., out}
  double dropout = 0.0;    // drop probability after each hidden layer (training only)
  double hiddenGain = 1.4142135623730951;  // orthogonal-init gain of hidden layers (sqrt 2)
  double outputGain = 1.0;                 // and of the output layer; biases start at 0
};

template <typename S>
class MlpT {
 public:
  MlpT() = default;
  MlpT(const MlpConfig& config, std::uint64_t seed);

  const MlpConfig& config() const { return config_; }
  int inputDim() const { return config_.sizes.front(); }
  int outputDim() const { return config_.sizes.back(); }
  int numLayers() const { return static_cast<int>(config_.sizes.size()) - 1; }
  Index numParams() const { return params_.size(); }
  // Multiply-adds per sample of one forward pass (FLOPs = 2x that).
  Index macsPerSample() const;

  VectorT<S>& params() { return params_; }
  const VectorT<S>& params() const { return params_; }
  VectorT<S>& grads() { return grads_; }
  const VectorT<S>& grads() const { return grads_; }
  Eigen::Map<MatrixT<S>> weight(int layer);
  Eigen::Map<VectorT<S>> bias(int layer);
  Eigen::Map<const MatrixT<S>> weight(int layer) const;
  Eigen::Map<const VectorT<S>> bias(int layer) const;

  // Preallocates the workspaces for batches of up to `batch` columns.
  void reserve(Index batch, bool inputGrad = false);
  // Forward over the columns of x (inputDim × n). training = true applies dropout. The result
  // (outputDim × n) stays valid until the next forward. Activations are kept for backward.
  ConstRefT<S> forward(const ConstRefT<S>& x, bool training);
  // The same, without copying x into the network's input workspace: backward reads x where it
  // lies, so x's storage must stay alive and unchanged until the matching backward (pass a
  // matrix or a block of one, not an expression, which would bind to a temporary). Results
  // are identical to forward().
  ConstRefT<S> forwardNoCopy(const ConstRefT<S>& x, bool training);
  // Backward of the last forward, given dLoss/dOutput (outputDim × n). Writes the parameter
  // gradients (adds to them if accumulate). If inputGrad, returns dLoss/dx (inputDim × n).
  ConstRefT<S> backward(const ConstRefT<S>& dOut, bool inputGrad = false, bool accumulate = false);
  void zeroGrads() { grads_.setZero(); }

  // Columns per depth-first pass of forward/backward (results do not depend on it beyond
  // float summation order of the bias gradient; the default keeps a chunk's activations in L2).
  void setChunk(Index columns) { chunk_ = columns > 0 ? columns : kDefaultChunk; }
  Index chunk() const { return chunk_; }

  // Reseeds the dropout stream (the constructor seeds it from its seed).
  void setDropoutSeed(std::uint64_t seed);

  // Config + parameters (as float32) into a payload, and back.
  void write(ByteWriter& out) const;
  static MlpT read(ByteReader& in);
  void save(const std::string& path) const;
  static MlpT load(const std::string& path);

 private:
  void layout();
  void reserveWork(Index batch, bool inputGrad, bool inputCopy);
  ConstRefT<S> run(bool training);
  // The input the last forward saw: input_ (a copy) or the caller's storage (forwardNoCopy).
  Eigen::Map<const MatrixT<S>, 0, Eigen::OuterStride<>> inputCols(Index c0, Index nc) const {
    return {inputData_ + c0 * inputLd_, inputDim(), nc, Eigen::OuterStride<>(inputLd_)};
  }
  MlpConfig config_;
  std::vector<Index> offsets_;  // start of layer l's W in params_
  VectorT<S> params_, grads_;
  std::vector<SplitMix64> dropoutRngs_;  // one stream per hidden layer
  // Workspaces: input copy, each layer's output, each layer's input gradient.
  MatrixT<S> input_;
  std::vector<MatrixT<S>> acts_, deltas_;
  Index capacity_ = 0;
  bool deltaInput_ = false;
  static constexpr Index kDefaultChunk = 1024;
  Index chunk_ = kDefaultChunk;
  Index batch_ = 0;  // columns of the last forward
  const S* inputData_ = nullptr;
  Index inputLd_ = 0;
  S dropoutScale_ = S(1);  // the scale the last forward applied (1 without dropout)
};

using Mlp = MlpT<float>;

}  // namespace prec::nn
