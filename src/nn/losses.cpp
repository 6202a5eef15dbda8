#include "nn/losses.h"

#include <cmath>

#include "util/error.h"

namespace prec::nn {

namespace {
template <typename S>
void sameShape(const char* what, Index r1, Index c1, Index r2, Index c2) {
  if (r1 != r2 || c1 != c2)
    throw Error(msg(what, ": shape ", r1, "x", c1, " does not match ", r2, "x", c2));
}
}  // namespace

template <typename S>
double mseLoss(const ConstRefT<S>& pred, const ConstRefT<S>& target, RefT<S> dPred) {
  sameShape<S>("mse target", target.rows(), target.cols(), pred.rows(), pred.cols());
  sameShape<S>("mse dPred", dPred.rows(), dPred.cols(), pred.rows(), pred.cols());
  const double numel = double(pred.size());
  if (numel == 0) throw Error("mse: empty batch (0 entries)");
  double sum = 0;
  const S scale = S(2.0 / numel);
  for (Index j = 0; j < pred.cols(); ++j) {
    const S* p = pred.col(j).data();
    const S* t = target.col(j).data();
    S* d = dPred.col(j).data();
    S colSum = 0;
    for (Index i = 0; i < pred.rows(); ++i) {
      const S e = p[i] - t[i];
      colSum += e * e;
      d[i] = scale * e;
    }
    sum += double(colSum);
  }
  return sum / numel;
}

template <typename S>
S softplus(S x) {
  return std::max(x, S(0)) + std::log1p(std::exp(-std::abs(x)));
}

template <typename S>
S bceLogLikelihood(S logit, S label) {
  return label * logit - softplus(logit);
}

template <typename S>
double bceWithLogits(const ConstRefT<S>& logits, const ConstVecRefT<S>& labels,
                     const ConstVecRefT<S>& weights, RefT<S> dLogits) {
  const Index n = logits.cols();
  if (logits.rows() != 1) throw Error(msg("bce logits: ", logits.rows(), " rows, expected 1"));
  if (labels.size() != n) throw Error(msg("bce labels: ", labels.size(), " entries, expected ", n));
  if (weights.size() != n)
    throw Error(msg("bce weights: ", weights.size(), " entries, expected ", n));
  sameShape<S>("bce dLogits", dLogits.rows(), dLogits.cols(), 1, n);
  if (n == 0) throw Error("bce: empty batch (0 samples)");
  double sum = 0;
  const S inv = S(1.0 / double(n));
  for (Index i = 0; i < n; ++i) {
    const S y = labels[i], w = weights[i], x = logits(0, i);
    if (!(y == S(0) || y == S(0.5) || y == S(1)))
      throw Error(msg("label ", i, ": value ", y, " is not one of 0, 0.5, 1"));
    if (!(w >= S(0) && std::isfinite(w)))
      throw Error(msg("weight ", i, ": value ", w, " is not finite and >= 0"));
    sum += double(w) * double(softplus(x) - y * x);
    const S sigmoid = S(1) / (S(1) + std::exp(-x));
    dLogits(0, i) = w * (sigmoid - y) * inv;
  }
  return sum / double(n);
}

template <typename S>
void segmentMeanForward(const ConstRefT<S>& perStep, Index T, RefT<S> out) {
  if (T <= 0) throw Error(msg("segment length: value ", T, " is not > 0"));
  if (perStep.cols() % T != 0)
    throw Error(msg("segment mean: ", perStep.cols(), " steps is not a multiple of T = ", T));
  sameShape<S>("segment mean out", out.rows(), out.cols(), perStep.rows(), perStep.cols() / T);
  const S inv = S(1) / S(T);
  for (Index s = 0; s < out.cols(); ++s)
    out.col(s) = perStep.middleCols(s * T, T).rowwise().sum() * inv;
}

template <typename S>
void segmentMeanBackward(const ConstRefT<S>& dOut, Index T, RefT<S> dPerStep) {
  if (T <= 0) throw Error(msg("segment length: value ", T, " is not > 0"));
  sameShape<S>("segment mean dPerStep", dPerStep.rows(), dPerStep.cols(), dOut.rows(),
               dOut.cols() * T);
  const S inv = S(1) / S(T);
  for (Index s = 0; s < dOut.cols(); ++s)
    dPerStep.middleCols(s * T, T) = (dOut.col(s) * inv).replicate(1, T);
}

#define PREC_NN_INSTANTIATE(S)                                                   \
  template double mseLoss<S>(const ConstRefT<S>&, const ConstRefT<S>&, RefT<S>); \
  template S softplus<S>(S);                                                     \
  template S bceLogLikelihood<S>(S, S);                                          \
  template double bceWithLogits<S>(const ConstRefT<S>&, const ConstVecRefT<S>&,  \
                                   const ConstVecRefT<S>&, RefT<S>);             \
  template void segmentMeanForward<S>(const ConstRefT<S>&, Index, RefT<S>);      \
  template void segmentMeanBackward<S>(const ConstRefT<S>&, Index, RefT<S>);
PREC_NN_INSTANTIATE(float)
PREC_NN_INSTANTIATE(double)
#undef PREC_NN_INSTANTIATE

}  // namespace prec::nn
