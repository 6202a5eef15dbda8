#pragma once
// The building blocks of an MLP as free functions on Eigen views, so each one can be
// gradient-checked on its own. A hidden layer is Y = dropout(relu(W X + b)): the GEMM goes
// to BLAS, then one fused pass adds the bias, clamps and applies the dropout mask.
#include "nn/rng.h"
#include "nn/types.h"

namespace prec::nn {

// Y = W X (+ b broadcast over columns). W: out×in, X: in×n, Y: out×n.
template <typename S>
void linearForward(const ConstRefT<S>& W, const ConstVecRefT<S>& b, const ConstRefT<S>& X,
                   RefT<S> Y);

// Given dY, writes (or adds, if accumulate) dW = dY Xᵀ and db = Σ_cols dY; if dX is non-null
// writes dX = Wᵀ dY. biasDone: db already holds Σ_cols dY (summed by reluDropoutBackward's
// fused pass), so it is left alone.
template <typename S>
void linearBackward(const ConstRefT<S>& W, const ConstRefT<S>& X, const ConstRefT<S>& dY,
                    RefT<S> dW, VecRefT<S> db, RefT<S>* dX, bool accumulate, bool biasDone = false);

// Dropout drawn from `rng` with drop probability p, quantised to multiples of 2^-16 (p = 0.1
// becomes 6554/65536); kept entries are scaled by 1/(1-p). rng == nullptr or p == 0: no
// dropout. Returns the scale applied to kept entries (1 when no dropout).
template <typename S>
S biasReluDropout(const ConstVecRefT<S>& b, RefT<S> Y, double p, SplitMix64* rng);

// Backward of biasReluDropout, in place, from its output alone: an entry passed iff its
// output is > 0 (a dropped or clamped entry is exactly 0), and then its gradient is scaled.
// If db is non-null, the same pass also writes (or adds, if accumulate) db = Σ_cols of the
// masked dY, in the column order linearBackward would use: the bias gradient of the layer
// below without a second pass over dY.
template <typename S>
void reluDropoutBackward(const ConstRefT<S>& Y, RefT<S> dY, S scale, VecRefT<S>* db = nullptr,
                         bool accumulate = false);

// The quantised drop threshold used by biasReluDropout (entries with u16 < threshold drop).
std::uint32_t dropThreshold(double p);

}  // namespace prec::nn
