// Hand-computed cases for the two-sided paired Wilcoxon signed-rank test.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/wilcoxon.h"
#include "util/error.h"

namespace prec::eval {
namespace {

TEST(Wilcoxon, ExactSmallSample) {
  // d = 1, 2, -3, 4, 5: W- = 3, W+ = 12. Subsets of {1..5} summing to <= 3: {}, {1}, {2},
  // {3}, {1,2} -> P(W <= 3) = 5/32, two-sided p = 10/32.
  const auto r = wilcoxonSignedRank({1, 2, -3, 4, 5}, {0, 0, 0, 0, 0});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n_used, 5);
  EXPECT_DOUBLE_EQ(r.statistic, 3.0);
  EXPECT_NEAR(r.p_value, 10.0 / 32.0, 1e-12);
}

TEST(Wilcoxon, ZerosAreDropped) {
  const auto r = wilcoxonSignedRank({1, 3, 2, -3, 4, 5}, {1, 2, 0, 0, 0, 0});
  EXPECT_EQ(r.n_used, 5);
  EXPECT_NEAR(r.p_value, 10.0 / 32.0, 1e-12);
}

TEST(Wilcoxon, AllOneSideExact) {
  // n = 10 all positive: P(W <= 0) = 1/1024, two-sided 2/1024.
  std::vector<double> x, y;
  for (int i = 1; i <= 10; ++i) {
    x.push_back(0.1 * i);
    y.push_back(0.0);
  }
  const auto r = wilcoxonSignedRank(x, y);
  EXPECT_NEAR(r.p_value, 2.0 / 1024.0, 1e-15);
  // Symmetric in the order of the samples.
  EXPECT_NEAR(wilcoxonSignedRank(y, x).p_value, r.p_value, 1e-15);
}

TEST(Wilcoxon, TiesUseTieCorrectedNormal) {
  // |d| = 1,1,2,3,3,3 -> ranks 1.5,1.5,3,5,5,5; W- = 3. mean 10.5,
  // var = 6*7*13/24 - ((2^3-2) + (3^3-3))/48 = 22.125, z = -7.5/sqrt(22.125).
  const auto r = wilcoxonSignedRank({1, 1, -2, 3, 3, 3}, {0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 3.0);
  const double z = -7.5 / std::sqrt(22.125);
  EXPECT_NEAR(r.p_value, std::erfc(-z / std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(r.p_value, 0.1108281, 1e-6);
}

TEST(Wilcoxon, IdenticalSamplesGivePOne) {
  const auto r = wilcoxonSignedRank({0.5, 0.25}, {0.5, 0.25});
  EXPECT_EQ(r.n_used, 0);
  EXPECT_EQ(r.p_value, 1.0);
}

TEST(Wilcoxon, RejectsMismatchedLengths) {
  EXPECT_THROW(wilcoxonSignedRank({1, 2}, {1}), Error);
}

}  // namespace
}  // namespace prec::eval
