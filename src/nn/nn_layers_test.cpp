// Finite-difference checks (double precision) of Linear, ReLU and dropout, and the dropout
// mask's statistics. Each layer's loss is L = sum(C ⊙ Y) for a fixed random C, so dL/dY = C.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/gemm.h"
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

// gemm() against Eigen's product for every transpose combination, on the general shape and on
// the three degenerate ones it routes around sgemm (m = 1 and n = 1: GEMV; k = 1: outer
// product), with beta 0 (C's old contents, even NaN, are ignored) and beta 1 (accumulate), on
// strided views.
TEST(NnLayers, GemmMatchesEigenOnGeneralGemvAndOuterShapes) {
  struct Shape {
    Index m, n, k;
  };
  unsigned seed = 10;
  for (const Shape sh : {Shape{4, 5, 3}, Shape{1, 7, 6}, Shape{6, 1, 5}, Shape{1, 1, 4},
                         Shape{5, 6, 1}, Shape{1, 4, 1}, Shape{3, 1, 1}})
    for (bool tA : {false, true})
      for (bool tB : {false, true})
        for (double beta : {0.0, 1.0}) {
          // Operands as blocks of larger matrices, so the leading dimensions exceed the rows.
          const Md Abig = random(tA ? sh.k + 2 : sh.m + 2, tA ? sh.m : sh.k, seed++);
          const Md Bbig = random(tB ? sh.n + 3 : sh.k + 3, tB ? sh.k : sh.n, seed++);
          const auto A = Abig.topRows(tA ? sh.k : sh.m);
          const auto B = Bbig.topRows(tB ? sh.n : sh.k);
          const Md opA = tA ? Md(A.transpose()) : Md(A);
          const Md opB = tB ? Md(B.transpose()) : Md(B);
          const Md C0 = random(sh.m, sh.n, seed++);
          Md Cbig = Md::Constant(sh.m + 1, sh.n, std::nan(""));
          Cbig.topRows(sh.m) = beta == 0.0 ? Md::Constant(sh.m, sh.n, std::nan("")) : C0;
          gemm<double>(A, tA, B, tB, Cbig.topRows(sh.m), 0.5, beta);
          const Md expect = 0.5 * opA * opB + (beta == 0.0 ? Md::Zero(sh.m, sh.n) : C0);
          EXPECT_LT((Cbig.topRows(sh.m) - expect).cwiseAbs().maxCoeff(), 1e-12)
              << "m=" << sh.m << " n=" << sh.n << " k=" << sh.k << " tA=" << tA << " tB=" << tB
              << " beta=" << beta;
          EXPECT_TRUE(Cbig.bottomRows(1).array().isNaN().all()) << "wrote outside C";
        }
  EXPECT_THROW(gemm<double>(Md::Ones(2, 3), false, Md::Ones(4, 2), false, Md(2, 2).leftCols(2)),
               Error);
}

// The fused mask + bias-gradient pass gives the same gradient as the mask, then the sum.
TEST(NnLayers, ReluBackwardWithBiasSumMatchesSeparatePasses) {
  const Index rows = 6, cols = 9;
  Md Y = random(rows, cols, 40);
  Y = Y.cwiseMax(0.0);
  const Md dY0 = random(rows, cols, 41);
  Md sep = dY0, fused = dY0;
  reluDropoutBackward<double>(Y, sep, 1.25);
  const Vd sum = sep.rowwise().sum();
  Vd db = Vd::Constant(rows, 7.0);
  VecRefT<double> dbRef(db);
  reluDropoutBackward<double>(Y, fused, 1.25, &dbRef, false);
  EXPECT_LT((fused - sep).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((db - sum).cwiseAbs().maxCoeff(), 1e-12);
  Md again = dY0;
  reluDropoutBackward<double>(Y, again, 1.25, &dbRef, true);  // accumulate adds the same again
  EXPECT_LT((db - 2 * sum).cwiseAbs().maxCoeff(), 1e-12);
  Vd wrong(rows + 1);
  VecRefT<double> wrongRef(wrong);
  EXPECT_THROW(reluDropoutBackward<double>(Y, again, 1.0, &wrongRef, false), Error);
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
