#include "nn/adamw.h"

#include <cmath>

#include "util/error.h"

namespace prec::nn {

template <typename S>
AdamWT<S>::AdamWT(const AdamWConfig& config, Index numParams)
    : config_(config), m_(VectorT<S>::Zero(numParams)), v_(VectorT<S>::Zero(numParams)) {}

template <typename S>
void AdamWT<S>::update(VecRefT<S> theta, const ConstVecRefT<S>& grad, Index offset) {
  const Index n = theta.size();
  if (grad.size() != n || offset + n > m_.size())
    throw Error(msg("adamw: ", n, " parameters / ", grad.size(), " gradients at offset ", offset,
                    " do not fit the optimiser state of ", m_.size()));
  const S b1 = S(config_.beta1), b2 = S(config_.beta2);
  const S decay = S(1.0 - config_.lr * config_.weightDecay);
  const S stepSize = S(config_.lr / c1_);
  const S invC2 = S(1.0 / c2_), eps = S(config_.eps);
  S* p = theta.data();
  const S* g = grad.data();
  S* m = m_.data() + offset;
  S* v = v_.data() + offset;
  for (Index i = 0; i < n; ++i) {
    m[i] = b1 * m[i] + (S(1) - b1) * g[i];
    v[i] = b2 * v[i] + (S(1) - b2) * g[i] * g[i];
    p[i] = p[i] * decay - stepSize * m[i] / (std::sqrt(v[i] * invC2) + eps);
  }
}

template <typename S>
void AdamWT<S>::step(VecRefT<S> theta, const ConstVecRefT<S>& grad) {
  if (theta.size() != m_.size())
    throw Error(msg("adamw: stepped ", theta.size(), " parameters, the state holds ", m_.size()));
  ++t_;
  c1_ = 1.0 - std::pow(config_.beta1, double(t_));
  c2_ = 1.0 - std::pow(config_.beta2, double(t_));
  update(theta, grad, 0);
}

template <typename S>
void AdamWT<S>::step(EnsembleT<S>& ensemble) {
  if (ensemble.numParams() != m_.size())
    throw Error(msg("adamw: ensemble has ", ensemble.numParams(), " parameters, the state holds ",
                    m_.size()));
  ++t_;
  c1_ = 1.0 - std::pow(config_.beta1, double(t_));
  c2_ = 1.0 - std::pow(config_.beta2, double(t_));
  Index offset = 0;
  for (int k = 0; k < ensemble.size(); ++k) {
    auto& net = ensemble.member(k);
    update(net.params(), net.grads(), offset);
    offset += net.numParams();
  }
}

template <typename S>
void AdamWT<S>::writeState(ByteWriter& out) const {
  out.pod<std::int64_t>(t_);
  out.pod<std::uint64_t>(static_cast<std::uint64_t>(m_.size()));
  out.raw(m_.data(), sizeof(S) * m_.size());
  out.raw(v_.data(), sizeof(S) * v_.size());
}

template <typename S>
void AdamWT<S>::readState(ByteReader& in) {
  const auto t = in.pod<std::int64_t>("adamw step count");
  const auto n = in.pod<std::uint64_t>("adamw state size");
  if (t < 0 || n != static_cast<std::uint64_t>(m_.size()))
    throw Error(msg(in.source(), ": adamw state of ", n, " parameters at step ", t,
                    ", the optimiser holds ", m_.size()));
  in.raw(m_.data(), sizeof(S) * m_.size(), "adamw first moments");
  in.raw(v_.data(), sizeof(S) * v_.size(), "adamw second moments");
  t_ = t;
}

template class AdamWT<float>;
template class AdamWT<double>;

}  // namespace prec::nn
