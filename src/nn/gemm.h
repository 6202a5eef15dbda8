#pragma once
// C = alpha op(A) op(B) + beta C as one BLAS call (OpenBLAS). Eigen's `C.noalias() = A * B`
// with EIGEN_USE_BLAS first zero-fills C and then calls sgemm with beta = 1: a whole extra
// write pass over every activation. Calling sgemm directly with beta = 0 (or 1 to accumulate
// gradients) avoids it.
#include "nn/types.h"

namespace prec::nn {

template <typename S>
void gemm(const ConstRefT<S>& A, bool transA, const ConstRefT<S>& B, bool transB, RefT<S> C,
          S alpha = S(1), S beta = S(0));

}  // namespace prec::nn
