#pragma once
// AdamW (Loshchilov & Hutter) with decoupled weight decay, as PyTorch's torch.optim.AdamW:
//   theta <- theta (1 - lr wd)
//   m <- b1 m + (1 - b1) g,   v <- b2 v + (1 - b2) g^2
//   theta <- theta - lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)
// Decay applies to every parameter, biases included (PyTorch's default).
#include "nn/ensemble.h"
#include "nn/mlp.h"

namespace prec::nn {

struct AdamWConfig {
  double lr = 3e-4;
  double weightDecay = 0.0;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

template <typename S>
class AdamWT {
 public:
  AdamWT() = default;
  AdamWT(const AdamWConfig& config, Index numParams);
  // One step on a flat parameter vector and its gradient.
  void step(VecRefT<S> theta, const ConstVecRefT<S>& grad);
  void step(MlpT<S>& net) { step(net.params(), net.grads()); }
  // One step for all members at once (state sized numParams() of the ensemble).
  void step(EnsembleT<S>& ensemble);

  AdamWConfig& config() { return config_; }
  long steps() const { return t_; }

  // The moments and step count (not the config), for training checkpoints that resume
  // bit for bit. readState throws naming the source when the sizes differ.
  void writeState(ByteWriter& out) const;
  void readState(ByteReader& in);

 private:
  void update(VecRefT<S> theta, const ConstVecRefT<S>& grad, Index offset);
  AdamWConfig config_;
  VectorT<S> m_, v_;
  long t_ = 0;
  double c1_ = 1, c2_ = 1;  // bias corrections of the current step
};

using AdamW = AdamWT<float>;

}  // namespace prec::nn
