#include "nn/layers.h"

#include <algorithm>
#include <cmath>

#include "nn/gemm.h"
#include "util/error.h"

namespace prec::nn {

std::uint32_t dropThreshold(double p) {
  if (!(p >= 0.0 && p < 1.0)) throw Error(msg("dropout: probability ", p, " is not in [0, 1)"));
  return static_cast<std::uint32_t>(std::lround(p * 65536.0));
}

template <typename S>
void linearForward(const ConstRefT<S>& W, const ConstVecRefT<S>& b, const ConstRefT<S>& X,
                   RefT<S> Y) {
  gemm<S>(W, false, X, false, Y);
  Y.colwise() += b;
}

template <typename S>
void linearBackward(const ConstRefT<S>& W, const ConstRefT<S>& X, const ConstRefT<S>& dY,
                    RefT<S> dW, VecRefT<S> db, RefT<S>* dX, bool accumulate, bool biasDone) {
  gemm<S>(dY, false, X, true, dW, S(1), accumulate ? S(1) : S(0));
  if (!biasDone) {
    if (!accumulate) db.setZero();
    for (Index j = 0; j < dY.cols(); ++j) db += dY.col(j);  // contiguous column sums
  }
  if (dX != nullptr) gemm<S>(W, true, dY, false, *dX);
}

template <typename S>
S biasReluDropout(const ConstVecRefT<S>& b, RefT<S> Y, double p, SplitMix64* rng) {
  const Index rows = Y.rows();
  const Index cols = Y.cols();
  const S* bias = b.data();
  if (rng == nullptr || p == 0.0) {
    for (Index j = 0; j < cols; ++j) {
      S* y = Y.col(j).data();
      for (Index i = 0; i < rows; ++i) y[i] = std::max(y[i] + bias[i], S(0));
    }
    return S(1);
  }
  const std::uint32_t threshold = dropThreshold(p);
  const S scale = S(1) / (S(1) - S(threshold) / S(65536));
  for (Index j = 0; j < cols; ++j) {
    S* y = Y.col(j).data();
    Index i = 0;
    for (; i + 4 <= rows; i += 4) {
      const std::uint64_t r = rng->next();
      for (int q = 0; q < 4; ++q) {
        const std::uint32_t u = static_cast<std::uint32_t>((r >> (16 * q)) & 0xFFFFu);
        const S keep = u >= threshold ? scale : S(0);
        y[i + q] = std::max(y[i + q] + bias[i + q], S(0)) * keep;
      }
    }
    if (i < rows) {
      const std::uint64_t r = rng->next();
      for (int q = 0; i < rows; ++i, ++q) {
        const std::uint32_t u = static_cast<std::uint32_t>((r >> (16 * q)) & 0xFFFFu);
        const S keep = u >= threshold ? scale : S(0);
        y[i] = std::max(y[i] + bias[i], S(0)) * keep;
      }
    }
  }
  return scale;
}

template <typename S>
void reluDropoutBackward(const ConstRefT<S>& Y, RefT<S> dY, S scale, VecRefT<S>* db,
                         bool accumulate) {
  const Index rows = Y.rows();
  if (db == nullptr) {
    for (Index j = 0; j < Y.cols(); ++j) {
      const S* y = Y.col(j).data();
      S* d = dY.col(j).data();
      for (Index i = 0; i < rows; ++i) d[i] = y[i] > S(0) ? d[i] * scale : S(0);
    }
    return;
  }
  if (db->size() != rows)
    throw Error(msg("relu backward: bias gradient has ", db->size(), " entries, expected ", rows));
  if (!accumulate) db->setZero();
  S* sum = db->data();
  for (Index j = 0; j < Y.cols(); ++j) {
    const S* y = Y.col(j).data();
    S* d = dY.col(j).data();
    for (Index i = 0; i < rows; ++i) {
      const S g = y[i] > S(0) ? d[i] * scale : S(0);
      d[i] = g;
      sum[i] += g;
    }
  }
}

#define PREC_NN_INSTANTIATE(S)                                                                     \
  template void linearForward<S>(const ConstRefT<S>&, const ConstVecRefT<S>&, const ConstRefT<S>&, \
                                 RefT<S>);                                                         \
  template void linearBackward<S>(const ConstRefT<S>&, const ConstRefT<S>&, const ConstRefT<S>&,   \
                                  RefT<S>, VecRefT<S>, RefT<S>*, bool, bool);                      \
  template S biasReluDropout<S>(const ConstVecRefT<S>&, RefT<S>, double, SplitMix64*);             \
  template void reluDropoutBackward<S>(const ConstRefT<S>&, RefT<S>, S, VecRefT<S>*, bool);
PREC_NN_INSTANTIATE(float)
PREC_NN_INSTANTIATE(double)
#undef PREC_NN_INSTANTIATE

}  // namespace prec::nn
