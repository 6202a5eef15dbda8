// Finite-difference checks (double precision) of Linear, ReLU and dropout, and the dropout
// mask's statistics. Each layer's loss is L = sum(C ⊙ Y) for a fixed random C, so dL/dY = C.
#include <gtest/gtest.h>

#include "nn/gradcheck.h"
#include "nn/layers.h"
#include "util/error.h"

namespace prec::nn {
namespace {

using Md = MatrixT<double>;
using Vd = VectorT<double>;
constexpr double kTol = 1e-6;  // double-precision central differences, see gradcheck.h

Md random(Index r, Index c, unsigned seed) {
  std::srand(seed);
  return Md::Random(r, c);
}

TEST(NnLayers, LinearGradientsMatchFiniteDifferences) {
  const Index in = 5, out = 4, n = 3;
  const Md C = random(out, n, 1);
  Md W = random(out, in, 2), X = random(in, n, 3);
  Vd b = Vd::Random(out);
  auto loss = [&](const Md& w, const Vd& bb, const Md& x) {
    Md Y(out, n);
    linearForward<double>(w, bb, x, Y);
    return (C.array() * Y.array()).sum();
  };
  Md dW(out, in), dX(in, n);
  Vd db(out);
  RefT<double> dXref(dX);
  linearBackward<double>(W, X, C, dW, db, &dXref, false);

  Eigen::VectorXd theta = Eigen::Map<Eigen::VectorXd>(W.data(), W.size());
  Eigen::VectorXd grad = Eigen::Map<Eigen::VectorXd>(dW.data(), dW.size());
  auto rW = checkGradient(
      [&](const Eigen::VectorXd& t) { return loss(Eigen::Map<const Md>(t.data(), out, in), b, X); },
      theta, grad);
  EXPECT_LT(rW.maxRelError, kTol);
  Eigen::VectorXd tb = b;
  auto rb = checkGradient([&](const Eigen::VectorXd& t) { return loss(W, t, X); }, tb, db);
  EXPECT_LT(rb.maxRelError, kTol);
  Eigen::VectorXd tx = Eigen::Map<Eigen::VectorXd>(X.data(), X.size());
  Eigen::VectorXd gx = Eigen::Map<Eigen::VectorXd>(dX.data(), dX.size());
  auto rx = checkGradient(
      [&](const Eigen::VectorXd& t) { return loss(W, b, Eigen::Map<const Md>(t.data(), in, n)); },
      tx, gx);
  EXPECT_LT(rx.maxRelError, kTol);

  // accumulate adds to what is there
  Md dW2 = Md::Ones(out, in);
  Vd db2 = Vd::Ones(out);
  linearBackward<double>(W, X, C, dW2, db2, nullptr, true);
  EXPECT_LT((dW2 - dW - Md::Ones(out, in)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((db2 - db - Vd::Ones(out)).cwiseAbs().maxCoeff(), 1e-12);
}

// ReLU (fused with the bias) and ReLU + dropout with a fixed mask: the mask comes from a
// generator reseeded identically at every evaluation, so every evaluation drops the same units.
void checkBiasRelu(double p) {
  const Index rows = 6, n = 5;
  const Md C = random(rows, n, 4);
  Md Z = random(rows, n, 5);
  const Vd b = Vd::Random(rows) * 0.5;
  auto forward = [&](const Md& z, Md& Y) {
    SplitMix64 rng(42);
    Y = z;
    return biasReluDropout<double>(b, Y, p, p > 0 ? &rng : nullptr);
  };
  Md Y;
  const double scale = forward(Z, Y);
  Md dZ = C;
  reluDropoutBackward<double>(Y, dZ, scale);
  Eigen::VectorXd theta = Eigen::Map<Eigen::VectorXd>(Z.data(), Z.size());
  Eigen::VectorXd grad = Eigen::Map<Eigen::VectorXd>(dZ.data(), dZ.size());
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        Md y;
        forward(Eigen::Map<const Md>(t.data(), rows, n), y);
        return (C.array() * y.array()).sum();
      },
      theta, grad);
  EXPECT_LT(r.maxRelError, kTol) << "p = " << p << " worst entry " << r.worst;
  // Not vacuous: some units pass and some are zeroed.
  EXPECT_GT((Y.array() > 0).count(), 0);
  EXPECT_GT((Y.array() == 0).count(), 0);
}

TEST(NnLayers, ReluGradientMatchesFiniteDifferences) {
  checkBiasRelu(0.0);
}
TEST(NnLayers, DropoutWithFixedMaskGradientMatchesFiniteDifferences) {
  checkBiasRelu(0.3);
}

TEST(NnLayers, DropoutDropsAtRateAndRescales) {
  const Index rows = 256, n = 400;
  Md Y = Md::Ones(rows, n);
  SplitMix64 rng(7);
  const double scale = biasReluDropout<double>(Vd::Zero(rows), Y, 0.1, &rng);
  const double dropped = double((Y.array() == 0).count()) / double(Y.size());
  EXPECT_NEAR(dropped, 0.1, 0.005);  // 102400 Bernoulli draws: sd 0.001
  EXPECT_NEAR(scale, 1.0 / (1.0 - 6554.0 / 65536.0), 1e-12);
  EXPECT_NEAR(Y.mean(), 1.0, 0.01);  // inverted dropout keeps the expectation
}

TEST(NnLayers, DropoutIsSeededAndDeterministic) {
  Md a = Md::Ones(16, 8), b = Md::Ones(16, 8), c = Md::Ones(16, 8);
  SplitMix64 r1(3), r2(3), r3(4);
  biasReluDropout<double>(Vd::Zero(16), a, 0.5, &r1);
  biasReluDropout<double>(Vd::Zero(16), b, 0.5, &r2);
  biasReluDropout<double>(Vd::Zero(16), c, 0.5, &r3);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(NnLayers, DropoutProbabilityOutOfRangeIsAnError) {
  Md y = Md::Ones(2, 2);
  SplitMix64 rng(1);
  EXPECT_THROW(biasReluDropout<double>(Vd::Zero(2), y, 1.0, &rng), Error);
  EXPECT_THROW(biasReluDropout<double>(Vd::Zero(2), y, -0.1, &rng), Error);
}

}  // namespace
}  // namespace prec::nn
