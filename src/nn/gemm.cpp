#include "nn/gemm.h"

#include <cblas.h>

#include <algorithm>

#include "nn/blas.h"
#include "util/error.h"

namespace prec::nn {

namespace {
int ld(Index outerStride, Index rows) {
  return int(std::max<Index>({outerStride, rows, 1}));
}

template <typename S>
void checkShapes(const ConstRefT<S>& A, bool transA, const ConstRefT<S>& B, bool transB,
                 const RefT<S>& C, Index& k) {
  const Index m = transA ? A.cols() : A.rows();
  k = transA ? A.rows() : A.cols();
  const Index kb = transB ? B.cols() : B.rows(), n = transB ? B.rows() : B.cols();
  if (m != C.rows() || n != C.cols() || k != kb)
    throw Error(msg("gemm: op(A) ", m, "x", k, " times op(B) ", kb, "x", n, " into C ", C.rows(),
                    "x", C.cols()));
}

void gemv(bool trans, int m, int n, float alpha, const float* a, int lda, const float* x, int incx,
          float beta, float* y, int incy) {
  cblas_sgemv(CblasColMajor, trans ? CblasTrans : CblasNoTrans, m, n, alpha, a, lda, x, incx, beta,
              y, incy);
}
void gemv(bool trans, int m, int n, double alpha, const double* a, int lda, const double* x,
          int incx, double beta, double* y, int incy) {
  cblas_dgemv(CblasColMajor, trans ? CblasTrans : CblasNoTrans, m, n, alpha, a, lda, x, incx, beta,
              y, incy);
}
void gemmCall(bool transA, bool transB, int m, int n, int k, float alpha, const float* a, int lda,
              const float* b, int ldb, float beta, float* c, int ldc) {
  cblas_sgemm(CblasColMajor, transA ? CblasTrans : CblasNoTrans, transB ? CblasTrans : CblasNoTrans,
              m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}
void gemmCall(bool transA, bool transB, int m, int n, int k, double alpha, const double* a, int lda,
              const double* b, int ldb, double beta, double* c, int ldc) {
  cblas_dgemm(CblasColMajor, transA ? CblasTrans : CblasNoTrans, transB ? CblasTrans : CblasNoTrans,
              m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}
}  // namespace

// Three degenerate shapes run at a fraction of sgemm's speed (it packs a whole operand for one
// row or column of work), so they are routed around it:
//   m == 1 (a 1-row output layer: forward W X, gradient dY Xᵀ): a GEMV, cᵀ = op(B)ᵀ aᵀ;
//   n == 1 (one sample, as a served policy's act(): W x):      a GEMV, c = op(A) b;
//   k == 1 (input gradient of a 1-row layer, Wᵀ dY):          an outer product, column by column.
// Each gives the same values as sgemm up to float summation order.
template <typename S>
void gemm(const ConstRefT<S>& A, bool transA, const ConstRefT<S>& B, bool transB, RefT<S> C,
          S alpha, S beta) {
  warmBlas();
  Index k;
  checkShapes<S>(A, transA, B, transB, C, k);
  if (C.size() == 0) return;
  const int m = int(C.rows()), n = int(C.cols());
  const int lda = ld(A.outerStride(), A.rows()), ldb = ld(B.outerStride(), B.rows());
  const int ldc = ld(C.outerStride(), C.rows());
  if (m == 1 && k > 0) {
    const int incA = transA ? 1 : lda;  // op(A) is 1 x k
    if (transB)                         // B is n x k
      gemv(false, n, int(k), alpha, B.data(), ldb, A.data(), incA, beta, C.data(), ldc);
    else  // B is k x n
      gemv(true, int(k), n, alpha, B.data(), ldb, A.data(), incA, beta, C.data(), ldc);
    return;
  }
  if (n == 1 && k > 0) {
    const int incB = transB ? ldb : 1;  // op(B) is k x 1
    if (transA)                         // A is k x m
      gemv(true, int(k), m, alpha, A.data(), lda, B.data(), incB, beta, C.data(), 1);
    else  // A is m x k
      gemv(false, m, int(k), alpha, A.data(), lda, B.data(), incB, beta, C.data(), 1);
    return;
  }
  if (k == 1) {
    const S* a = A.data();  // op(A) is m x 1
    const Index incA = transA ? lda : 1;
    const S* b = B.data();  // op(B) is 1 x n
    const Index incB = transB ? 1 : ldb;
    for (Index j = 0; j < n; ++j) {
      S* c = C.data() + j * ldc;
      const S bj = alpha * b[j * incB];
      if (beta == S(0))
        for (Index i = 0; i < m; ++i) c[i] = a[i * incA] * bj;
      else
        for (Index i = 0; i < m; ++i) c[i] = beta * c[i] + a[i * incA] * bj;
    }
    return;
  }
  gemmCall(transA, transB, m, n, int(k), alpha, A.data(), lda, B.data(), ldb, beta, C.data(), ldc);
}

template void gemm<float>(const ConstRefT<float>&, bool, const ConstRefT<float>&, bool, RefT<float>,
                          float, float);
template void gemm<double>(const ConstRefT<double>&, bool, const ConstRefT<double>&, bool,
                           RefT<double>, double, double);

}  // namespace prec::nn
