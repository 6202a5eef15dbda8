// warmBlas runs its 2-thread sgemm once and hands the caller's thread count back.
#include <gtest/gtest.h>

#include "nn/blas.h"
#include "nn/gemm.h"

extern "C" void openblas_set_num_threads(int);

namespace prec::nn {
namespace {

TEST(Blas, WarmRestoresTheCallersThreadCount) {
  openblas_set_num_threads(1);  // straight to OpenBLAS: setBlasThreads would warm first
  warmBlas();
  EXPECT_EQ(blasThreads(), 1);
  EXPECT_EQ(setBlasThreads(2), 1);
  warmBlas();  // a second call does nothing, so the count stays the caller's
  EXPECT_EQ(blasThreads(), 2);
  EXPECT_EQ(setBlasThreads(1), 2);
}

TEST(Blas, GemmGivesTheProductAfterTheWarmUp) {
  setBlasThreads(1);
  Matrix a(2, 3), b(3, 2), c(2, 2);
  a << 1, 2, 3, 4, 5, 6;
  b << 1, 0, 0, 1, 1, 1;
  gemm<float>(a, false, b, false, c);
  Matrix expected(2, 2);
  expected << 4, 5, 10, 11;
  EXPECT_TRUE(c.isApprox(expected));
}

}  // namespace
}  // namespace prec::nn
