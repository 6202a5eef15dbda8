#include "nn/gemm.h"

#include <cblas.h>

#include <algorithm>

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
}  // namespace

template <>
void gemm<float>(const ConstRefT<float>& A, bool transA, const ConstRefT<float>& B, bool transB,
                 RefT<float> C, float alpha, float beta) {
  Index k;
  checkShapes<float>(A, transA, B, transB, C, k);
  if (C.size() == 0) return;
  cblas_sgemm(CblasColMajor, transA ? CblasTrans : CblasNoTrans, transB ? CblasTrans : CblasNoTrans,
              int(C.rows()), int(C.cols()), int(k), alpha, A.data(), ld(A.outerStride(), A.rows()),
              B.data(), ld(B.outerStride(), B.rows()), beta, C.data(),
              ld(C.outerStride(), C.rows()));
}

template <>
void gemm<double>(const ConstRefT<double>& A, bool transA, const ConstRefT<double>& B, bool transB,
                  RefT<double> C, double alpha, double beta) {
  Index k;
  checkShapes<double>(A, transA, B, transB, C, k);
  if (C.size() == 0) return;
  cblas_dgemm(CblasColMajor, transA ? CblasTrans : CblasNoTrans, transB ? CblasTrans : CblasNoTrans,
              int(C.rows()), int(C.cols()), int(k), alpha, A.data(), ld(A.outerStride(), A.rows()),
              B.data(), ld(B.outerStride(), B.rows()), beta, C.data(),
              ld(C.outerStride(), C.rows()));
}

}  // namespace prec::nn
