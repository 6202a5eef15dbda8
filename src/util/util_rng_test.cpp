// SplitMix64 against the reference outputs of Vigna's splitmix64.c (seed 0), and the direct
// n-th draw against drawing n times (users' per-index streams and the pool episode seeds rely
// on it for their recorded values).
#include <gtest/gtest.h>

#include "util/rng.h"

namespace prec {
namespace {

TEST(SplitMix64, MatchesTheReferenceSequence) {
  SplitMix64 g(0);
  EXPECT_EQ(g.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(g.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(g.next(), 0x06C45D188009454FULL);
}

TEST(SplitMix64, DirectDrawEqualsDrawingInTurn) {
  for (const std::uint64_t seed : {0ULL, 1ULL, 0xDEADBEEFULL, ~0ULL}) {
    SplitMix64 g(seed);
    for (std::uint64_t n = 0; n < 50; ++n) EXPECT_EQ(splitMix64Draw(seed, n), g.next()) << n;
  }
}

TEST(SplitMix64, DerivedStreamsDiffer) {
  EXPECT_NE(deriveSeed(7, 0), deriveSeed(7, 1));
  EXPECT_NE(deriveSeed(7, 0), deriveSeed(8, 0));
  EXPECT_EQ(deriveSeed(7, 3), deriveSeed(7, 3));
}

}  // namespace
}  // namespace prec
