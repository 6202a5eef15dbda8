#pragma once
// Losses that return their value and write dLoss/dInput (no autodiff). Shapes follow the
// network outputs: one column per sample.
#include "nn/types.h"

namespace prec::nn {

// Mean squared error over all entries, as torch's F.mse_loss: L = mean((P - T)^2),
// dP = 2 (P - T) / numel. The SPR loss.
template <typename S>
double mseLoss(const ConstRefT<S>& pred, const ConstRefT<S>& target, RefT<S> dPred);

// log(1 + e^x) without overflow.
template <typename S>
S softplus(S x);
// Log-likelihood of a soft label y under logit x: y log s(x) + (1 - y) log(1 - s(x)) =
// y x - softplus(x). The E-step sums these.
template <typename S>
S bceLogLikelihood(S logit, S label);

// Weighted BCE with logits and soft labels: logits is 1 × n; labels and weights have n
// entries; labels must be 0, 0.5 or 1 and weights finite and >= 0 (a skipped label has
// weight 0). L = (1/n) sum_i w_i (softplus(x_i) - y_i x_i), dx_i = w_i (sigmoid(x_i) - y_i) / n.
// The normaliser is the sample count n, not sum(w), so a zero weight changes nothing.
template <typename S>
double bceWithLogits(const ConstRefT<S>& logits, const ConstVecRefT<S>& labels,
                     const ConstVecRefT<S>& weights, RefT<S> dLogits);

// Segment mean: perStep is R × (S·T), segment s covering columns [s T, (s+1) T);
// out (R × S) is the mean over its T steps. Backward spreads dOut / T over the steps.
template <typename S>
void segmentMeanForward(const ConstRefT<S>& perStep, Index T, RefT<S> out);
template <typename S>
void segmentMeanBackward(const ConstRefT<S>& dOut, Index T, RefT<S> dPerStep);

}  // namespace prec::nn
