// Finite-difference checks (double) of every loss: MSE, weighted soft-label BCE with logits,
// and the segment mean; plus hand-computed values and the input validation.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/gradcheck.h"
#include "nn/losses.h"
#include "util/error.h"

namespace prec::nn {
namespace {

using Md = MatrixT<double>;
using Vd = VectorT<double>;
constexpr double kTol = 1e-6;

Eigen::VectorXd flat(const Md& m) {
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

TEST(NnLosses, MseValueAndGradient) {
  std::srand(11);
  Md P = Md::Random(3, 4), T = Md::Random(3, 4), dP(3, 4);
  const double loss = mseLoss<double>(P, T, dP);
  EXPECT_NEAR(loss, (P - T).squaredNorm() / 12.0, 1e-14);
  Eigen::VectorXd theta = flat(P);
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        Md d(3, 4);
        return mseLoss<double>(Eigen::Map<const Md>(t.data(), 3, 4), T, d);
      },
      theta, flat(dP));
  EXPECT_LT(r.maxRelError, kTol);
}

TEST(NnLosses, BceHandComputedCase) {
  // x = 0: softplus(0) = log 2, so each term is w log 2 regardless of y.
  Md x = Md::Zero(1, 3), dx(1, 3);
  Vd y(3), w(3);
  y << 0, 0.5, 1;
  w << 1, 2, 0;
  const double loss = bceWithLogits<double>(x, y, w, dx);
  EXPECT_NEAR(loss, (1 + 2) * std::log(2.0) / 3.0, 1e-14);
  EXPECT_NEAR(dx(0, 0), 1 * (0.5 - 0) / 3.0, 1e-14);
  EXPECT_NEAR(dx(0, 1), 0.0, 1e-14);  // soft label 0.5 at sigmoid 0.5: no pull
  EXPECT_NEAR(dx(0, 2), 0.0, 1e-14);  // weight 0 (a skip) contributes nothing
}

TEST(NnLosses, WeightedSoftLabelBceGradientMatchesFiniteDifferences) {
  const Index n = 9;
  std::srand(12);
  Md x = Md::Random(1, n) * 4.0, dx(1, n);
  Vd y(n), w(n);
  y << 0, 0.5, 1, 1, 0.5, 0, 1, 0, 0.5;
  w << 1, 0.05, 1, 0, 2, 0.3, 1, 1, 0.7;
  bceWithLogits<double>(x, y, w, dx);
  Eigen::VectorXd theta = flat(x);
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        Md d(1, n);
        return bceWithLogits<double>(Eigen::Map<const Md>(t.data(), 1, n), y, w, d);
      },
      theta, flat(dx));
  EXPECT_LT(r.maxRelError, kTol);
}

TEST(NnLosses, BceIsStableForLargeLogits) {
  Md x(1, 2), dx(1, 2);
  x << 200, -200;
  Vd y(2), w = Vd::Ones(2);
  y << 0, 1;
  const double loss = bceWithLogits<double>(x, y, w, dx);
  EXPECT_NEAR(loss, 200.0, 1e-9);
  EXPECT_NEAR(bceLogLikelihood<double>(-200, 1), -200.0, 1e-9);
  EXPECT_TRUE(std::isfinite(dx(0, 0)) && std::isfinite(dx(0, 1)));
}

TEST(NnLosses, BceRejectsBadLabelsAndWeightsNamingThem) {
  Md x = Md::Zero(1, 3), dx(1, 3);
  Vd y(3), w = Vd::Ones(3);
  y << 0, 0.7, 1;
  try {
    bceWithLogits<double>(x, y, w, dx);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "label 1: value 0.7 is not one of 0, 0.5, 1");
  }
  y << 0, 0.5, 1;
  w << 1, -1, 1;
  EXPECT_THROW(bceWithLogits<double>(x, y, w, dx), Error);
  w << 1, 1, std::nan("");
  EXPECT_THROW(bceWithLogits<double>(x, y, w, dx), Error);
}

TEST(NnLosses, SegmentMeanForwardBackward) {
  const Index T = 4, segments = 3, rows = 2;
  std::srand(13);
  Md steps = Md::Random(rows, segments * T);
  Md out(rows, segments);
  segmentMeanForward<double>(steps, T, out);
  EXPECT_NEAR(out(1, 2), steps.block(1, 8, 1, 4).mean(), 1e-14);
  // Gradient of L = sum(C ⊙ segmentMean(steps)).
  const Md C = Md::Random(rows, segments);
  Md dSteps(rows, segments * T);
  segmentMeanBackward<double>(C, T, dSteps);
  Eigen::VectorXd theta = flat(steps);
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        Md o(rows, segments);
        segmentMeanForward<double>(Eigen::Map<const Md>(t.data(), rows, segments * T), T, o);
        return (C.array() * o.array()).sum();
      },
      theta, flat(dSteps));
  EXPECT_LT(r.maxRelError, kTol);
  Md bad(rows, 2);
  EXPECT_THROW(segmentMeanForward<double>(steps, 5, bad), Error);
}

TEST(NnLosses, SegmentMeanThenBceChainsToPerStepGradients) {
  // The reward-head loss: per-step logits -> segment score -> weighted BCE.
  const Index T = 5, segments = 4;
  std::srand(14);
  Md steps = Md::Random(1, segments * T) * 2.0;
  Vd y(segments), w(segments);
  y << 1, 0, 0.5, 1;
  w << 1, 1, 0.05, 0;
  auto loss = [&](const Md& s, Md* dSteps) {
    Md score(1, segments), dScore(1, segments);
    segmentMeanForward<double>(s, T, score);
    const double l = bceWithLogits<double>(score, y, w, dScore);
    if (dSteps) segmentMeanBackward<double>(dScore, T, *dSteps);
    return l;
  };
  Md dSteps(1, segments * T);
  loss(steps, &dSteps);
  Eigen::VectorXd theta = flat(steps);
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        return loss(Eigen::Map<const Md>(t.data(), 1, segments * T), nullptr);
      },
      theta, flat(dSteps));
  EXPECT_LT(r.maxRelError, kTol);
}

}  // namespace
}  // namespace prec::nn
