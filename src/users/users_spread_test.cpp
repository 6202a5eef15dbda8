#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "users/spread.h"

namespace prec::users {
namespace {

// A pool with only its episode and segment index (the split reads nothing else): episode e has
// e % 4 segments of 50 steps, and a 10-step tail no segment covers.
data::Pool indexOnlyPool(int episodes) {
  data::Pool pool;
  pool.segment_length = 50;
  std::int64_t t = 0;
  for (int e = 0; e < episodes; ++e) {
    const int segments = e % 4;
    pool.episodes.push_back({t, segments * 50 + 10, data::Tier::kUnknown, 0.0});
    for (int s = 0; s < segments; ++s) pool.segment_starts.push_back(t + 50 * s);
    t += segments * 50 + 10;
  }
  return pool;
}

std::int64_t episodeOf(const data::Pool& pool, std::int64_t start) {
  for (std::size_t e = 0; e < pool.episodes.size(); ++e)
    if (start >= pool.episodes[e].start && start < pool.episodes[e].start + pool.episodes[e].length)
      return static_cast<std::int64_t>(e);
  return -1;
}

TEST(UsersSpread, SplitKeepsEpisodesWholeAndCoversEverySegmentOnce) {
  const data::Pool pool = indexOnlyPool(101);
  const SegmentHalves h = splitSegmentsByEpisode(pool, 7);
  std::vector<std::int64_t> both = h.fit.segment_starts;
  both.insert(both.end(), h.check.segment_starts.begin(), h.check.segment_starts.end());
  std::sort(both.begin(), both.end());
  EXPECT_EQ(both, pool.segment_starts);

  std::set<std::int64_t> fit_episodes, check_episodes;
  for (const auto s : h.fit.segment_starts) fit_episodes.insert(episodeOf(pool, s));
  for (const auto s : h.check.segment_starts) check_episodes.insert(episodeOf(pool, s));
  for (const auto e : fit_episodes) EXPECT_EQ(check_episodes.count(e), 0u) << "episode " << e;

  // fit stops taking episodes once it holds half; an episode has at most 3 segments.
  const std::size_t half = (pool.segment_starts.size() + 1) / 2;
  EXPECT_GE(h.fit.segment_starts.size(), half);
  EXPECT_LT(h.fit.segment_starts.size(), half + 3);
  EXPECT_TRUE(std::is_sorted(h.fit.segment_starts.begin(), h.fit.segment_starts.end()));
  EXPECT_TRUE(std::is_sorted(h.check.segment_starts.begin(), h.check.segment_starts.end()));
}

TEST(UsersSpread, SplitIsSeeded) {
  const data::Pool pool = indexOnlyPool(101);
  EXPECT_EQ(splitSegmentsByEpisode(pool, 3).fit.segment_starts,
            splitSegmentsByEpisode(pool, 3).fit.segment_starts);
  EXPECT_NE(splitSegmentsByEpisode(pool, 3).fit.segment_starts,
            splitSegmentsByEpisode(pool, 4).fit.segment_starts);
}

TEST(UsersSpread, SegmentOutsideEveryEpisodeIsAnError) {
  data::Pool pool = indexOnlyPool(5);
  pool.segment_starts.push_back(100000);
  EXPECT_THROW(splitSegmentsByEpisode(pool, 0), Error);
}

TEST(UsersSpread, RulesNameTheComponentThatFails) {
  // Column 0 spreads evenly over [0, 1]; column 1 is constant; column 2 repeats column 0.
  Eigen::MatrixXd phi(101, 3);
  for (int j = 0; j < 101; ++j) phi.row(j) << j / 100.0, 0.5, j / 100.0;
  const SpreadStats s = spreadOf(phi, {"a", "b", "c"});
  EXPECT_FALSE(s.pass);
  EXPECT_NEAR(s.std[0], std::sqrt(858.5) / 100, 1e-12);  // sample variance of 0..100 is 858.5
  EXPECT_NEAR(s.p95[0] - s.p05[0], 0.9, 1e-12);
  EXPECT_NEAR(s.corr(0, 2), 1.0, 1e-12);
  std::string all;
  for (const auto& f : s.failures) all += f + "\n";
  EXPECT_NE(all.find("b: std "), std::string::npos) << all;
  EXPECT_NE(all.find("b: p95-p05 0 < 0.5"), std::string::npos) << all;
  EXPECT_NE(all.find("a vs c: |corr| 1 > 0.8"), std::string::npos) << all;
  EXPECT_EQ(s.failures.size(), 3u) << all;

  // Three permutations of the same even spread: every rule holds.
  for (int j = 0; j < 101; ++j)
    phi.row(j) << j / 100.0, ((j * 37) % 101) / 100.0, ((j * 59) % 101) / 100.0;
  const SpreadStats ok = spreadOf(phi, {"a", "b", "c"});
  EXPECT_TRUE(ok.pass) << formatSpread(ok);
}

}  // namespace
}  // namespace prec::users
