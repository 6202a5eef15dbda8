// The descriptor probe: ridge R^2 on held-out rows against closed forms (an exact linear target,
// an unrelated one, the fit-mean predictor an infinite ridge leaves), segment means against
// hand sums, and a whole probe on hand-made hopper segments whose phi is near-linear in them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "eval/feature_probe.h"
#include "learning/labelled_segments.h"
#include "users/users_test_support.h"
#include "util/error.h"

namespace prec::eval {
namespace {

Eigen::MatrixXd gaussian(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = n(rng);
  return m;
}

TEST(FeatureProbe, RecoversAnExactLinearTarget) {
  const Eigen::MatrixXd x_fit = gaussian(200, 5, 1), x_check = gaussian(150, 5, 2);
  const Eigen::MatrixXd b = gaussian(5, 2, 3);
  const Eigen::RowVector2d c(0.4, -1.0);
  const std::vector<double> r2 =
      ridgeHeldOutR2(x_fit, (x_fit * b).rowwise() + c, x_check, (x_check * b).rowwise() + c, 1e-9);
  ASSERT_EQ(r2.size(), 2u);
  EXPECT_GT(r2[0], 1.0 - 1e-9);
  EXPECT_GT(r2[1], 1.0 - 1e-9);
}

TEST(FeatureProbe, AnUnrelatedTargetScoresAboutZero) {
  const std::vector<double> r2 = ridgeHeldOutR2(gaussian(300, 5, 4), gaussian(300, 1, 5),
                                                gaussian(300, 5, 6), gaussian(300, 1, 7), 1.0);
  EXPECT_LT(r2[0], 0.03);
  EXPECT_GT(r2[0], -0.1);
}

TEST(FeatureProbe, AnInfiniteRidgePredictsTheFitMean) {
  const Eigen::MatrixXd x_fit = gaussian(50, 3, 8), x_check = gaussian(40, 3, 9);
  const Eigen::MatrixXd y_fit = gaussian(50, 1, 10).array() + 2.0;
  const Eigen::MatrixXd y_check = gaussian(40, 1, 11).array() + 1.5;
  const double fit_mean = y_fit.mean(), check_mean = y_check.mean();
  const double expected = 1.0 - (y_check.array() - fit_mean).square().sum() /
                                    (y_check.array() - check_mean).square().sum();
  EXPECT_NEAR(ridgeHeldOutR2(x_fit, y_fit, x_check, y_check, 1e14)[0], expected, 1e-9);
  EXPECT_LT(expected, 0.0);  // the check rows' mean differs from the fit rows'
}

TEST(FeatureProbe, AConstantColumnChangesNothing) {
  const Eigen::MatrixXd x_fit = gaussian(80, 3, 12), x_check = gaussian(60, 3, 13);
  const Eigen::MatrixXd y_fit = x_fit.col(0) + 0.5 * gaussian(80, 1, 14);
  const Eigen::MatrixXd y_check = x_check.col(0) + 0.5 * gaussian(60, 1, 15);
  Eigen::MatrixXd wide_fit(80, 4), wide_check(60, 4);
  wide_fit << x_fit, Eigen::VectorXd::Constant(80, 3.0);
  wide_check << x_check, Eigen::VectorXd::Constant(60, 7.0);
  const double narrow = ridgeHeldOutR2(x_fit, y_fit, x_check, y_check, 1.0)[0];
  EXPECT_NEAR(ridgeHeldOutR2(wide_fit, y_fit, wide_check, y_check, 1.0)[0], narrow, 1e-12);
  EXPECT_GT(narrow, 0.6);
}

TEST(FeatureProbe, BadArgumentsNameWhatIsWrong) {
  const Eigen::MatrixXd x = gaussian(10, 2, 16), y = gaussian(10, 1, 17);
  EXPECT_THROW(ridgeHeldOutR2(x, y, x, y, -1.0), Error);
  EXPECT_THROW(ridgeHeldOutR2(x, gaussian(9, 1, 18), x, y, 1.0), Error);
  EXPECT_THROW(ridgeHeldOutR2(x, y, gaussian(10, 3, 19), y, 1.0), Error);
  EXPECT_THROW(ridgeHeldOutR2(x.topRows(1), y.topRows(1), x, y, 1.0), Error);
  try {
    ridgeHeldOutR2(x, y, x, y, -2.0);
    FAIL() << "a negative ridge was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ridge -2"), std::string::npos) << e.what();
  }
}

TEST(FeatureProbe, SegmentMeansAreTheMeansOfTheirSteps) {
  nn::Matrix per_step(2, 4);  // two segments of two steps
  per_step << 1, 3, 10, 20,   //
      -1, 5, 0, 4;
  Eigen::MatrixXd expected(2, 2);
  expected << 2, 2, 15, 2;
  EXPECT_TRUE(learning::segmentMeans(per_step, 2).isApprox(expected));

  using users::testing::HopperSegment;
  const data::Pool pool =
      users::testing::hopperPool({HopperSegment(0.1, 0.5, 2.0), HopperSegment(0.3, -1.0, 1.0)});
  const Eigen::MatrixXd m = segmentMeanInputs(pool, InputStatistics::kMeansAndSquares);
  ASSERT_EQ(m.rows(), 2);
  ASSERT_EQ(m.cols(), 28);
  EXPECT_NEAR(m(0, 0), 1.25, 1e-6);      // height
  EXPECT_NEAR(m(1, 1), 0.3, 1e-6);       // pitch
  EXPECT_NEAR(m(0, 8), 0.0, 1e-6);       // a joint rate alternating +2, -2
  EXPECT_NEAR(m(0, 14 + 8), 4.0, 1e-5);  // its square
  EXPECT_NEAR(m(1, 11), -1.0, 1e-6);     // the first action
  EXPECT_NEAR(m(1, 14 + 11), 1.0, 1e-6);
  EXPECT_EQ(segmentMeanInputs(pool, InputStatistics::kMeans).cols(), 14);
  const Eigen::MatrixXd d = segmentMeanInputs(pool, InputStatistics::kSquaresAndDifferences);
  ASSERT_EQ(d.cols(), 42);
  EXPECT_TRUE(d.leftCols(28).isApprox(m));
  EXPECT_NEAR(d(0, 28 + 8), 16.0, 1e-5);  // (+2 - -2)^2 at every one of the 49 pairs
  EXPECT_NEAR(d(1, 28 + 8), 4.0, 1e-5);   // (+1 - -1)^2
  EXPECT_NEAR(d(0, 28 + 0), 0.0, 1e-9);   // constant height
  EXPECT_NEAR(d(1, 28 + 11), 0.0, 1e-9);  // constant action
}

// Hopper segments with pitch and action in [0, 0.2], one episode each: posture phi = 1 / (1 +
// pitch) and energy phi = 1 / (1 + a qd) are near-linear in the segment means, gait is constant.
TEST(FeatureProbe, ReadsNearLinearDescriptorsOffSegmentMeans) {
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> u(0.0, 0.2);
  std::vector<users::testing::HopperSegment> segs;
  for (int s = 0; s < 40; ++s) segs.emplace_back(u(rng), u(rng), 1.0);
  data::Pool pool = users::testing::hopperPool(segs);
  for (const std::int64_t start : pool.segment_starts) pool.episodes.push_back({start, 50});
  pool.next_observations = pool.observations;  // the encoder reads (s, a) only
  nn::Mlp net(nn::MlpConfig{{14, 16, 8}}, 21);
  learning::Encoder encoder(net, nn::Vector::Zero(14), nn::Vector::Ones(14), 11, 3);

  users::DescriptorConfig params = users::testing::unitParams("hopper");
  params.names = {"energy", "posture", "gait"};
  const DescriptorProbe p = probeDescriptors(pool, encoder, params, 3, 1e-6);
  EXPECT_EQ(p.fit_segments + p.check_segments, 40);
  EXPECT_EQ(p.fit_segments, 20);
  EXPECT_GT(p.inputs[0], 0.99);  // energy
  EXPECT_GT(p.inputs[1], 0.99);  // posture
  EXPECT_EQ(p.inputs[2], 0.0);   // constant gait: nothing to explain
  EXPECT_GT(p.input_moments[1], 0.99);
  EXPECT_GT(p.spr_and_moments[1], 0.99);
  for (const double r : p.spr) EXPECT_LE(r, 1.0);
  EXPECT_NE(formatProbe(p).find("| posture"), std::string::npos) << formatProbe(p);
}

// Hopper segments whose joint rates mix a slow swing (weight 1 - m) with step-to-step jitter
// (weight m, m uniform in [0, 1]): gait regularity moves with m while the rates' mean and
// variance stay alike, so only the step differences carry it.
TEST(FeatureProbe, StepDifferencesCarryGaitRegularity) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<users::testing::HopperSegment> segs;
  for (int s = 0; s < 60; ++s) {
    users::testing::HopperSegment seg(0.1, 0.5, 1.0);
    const double m = u(rng), phase = 6.283185 * u(rng);
    for (int t = 0; t < seg.length; ++t) {
      const double swing = std::sqrt(2.0) * std::cos(6.283185 * t / 25.0 + phase);
      const double rate = (1 - m) * swing + m * (t % 2 ? -1.0 : 1.0);
      for (int j = 0; j < 3; ++j) seg.obs[t * 11 + 8 + j] = static_cast<float>(rate);
    }
    segs.push_back(seg);
  }
  data::Pool pool = users::testing::hopperPool(segs);
  for (const std::int64_t start : pool.segment_starts) pool.episodes.push_back({start, 50});
  pool.next_observations = pool.observations;
  nn::Mlp net(nn::MlpConfig{{14, 16, 8}}, 21);
  learning::Encoder encoder(net, nn::Vector::Zero(14), nn::Vector::Ones(14), 11, 3);
  users::DescriptorConfig params = users::testing::unitParams("hopper");
  params.names = {"energy", "posture", "gait"};
  const DescriptorProbe p = probeDescriptors(pool, encoder, params, 4, 1e-6);
  std::printf("gait R^2: squares %.3f, with step differences %.3f\n", p.input_moments[2],
              p.step_differences[2]);
  EXPECT_GT(p.step_differences[2], 0.9) << formatProbe(p);
  EXPECT_LT(p.input_moments[2], p.step_differences[2] - 0.2) << formatProbe(p);
}

}  // namespace
}  // namespace prec::eval
