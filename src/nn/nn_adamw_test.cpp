// AdamW against steps computed by hand from the update rule (PyTorch's AdamW semantics).
#include <gtest/gtest.h>

#include <cmath>

#include "nn/adamw.h"
#include "util/error.h"

namespace prec::nn {
namespace {

TEST(NnAdamW, TwoStepsMatchHandComputation) {
  AdamWConfig c;
  c.lr = 0.1;
  c.weightDecay = 0.5;
  AdamWT<double> opt(c, 2);
  VectorT<double> theta(2), g(2);
  theta << 1.0, -2.0;
  g << 0.5, -4.0;
  opt.step(theta, g);
  // Step 1: m = 0.1 g, v = 0.001 g^2, mhat = g, vhat = g^2, so the Adam part is
  // lr * sign(g) (up to eps); decay first multiplies by 1 - 0.1*0.5 = 0.95.
  EXPECT_NEAR(theta[0], 1.0 * 0.95 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_NEAR(theta[1], -2.0 * 0.95 + 0.1 * 4.0 / (4.0 + 1e-8), 1e-12);
  // Step 2 with a new gradient, by the formulas.
  VectorT<double> g2(2);
  g2 << -1.0, 2.0;
  const double t0 = theta[0];
  opt.step(theta, g2);
  const double m = 0.9 * (0.1 * 0.5) + 0.1 * -1.0;
  const double v = 0.999 * (0.001 * 0.25) + 0.001 * 1.0;
  const double mhat = m / (1 - 0.81), vhat = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(theta[0], t0 * 0.95 - 0.1 * mhat / (std::sqrt(vhat) + 1e-8), 1e-12);
  EXPECT_EQ(opt.steps(), 2);
}

TEST(NnAdamW, DecayIsDecoupledFromTheGradient) {
  // Zero gradient: Adam's part is 0/(0+eps) = 0, only the decay moves the weights.
  AdamWConfig c;
  c.lr = 0.01;
  c.weightDecay = 0.1;
  AdamWT<double> opt(c, 3);
  VectorT<double> theta = VectorT<double>::Constant(3, 2.0), g = VectorT<double>::Zero(3);
  opt.step(theta, g);
  EXPECT_NEAR(theta[1], 2.0 * (1 - 0.001), 1e-15);
}

TEST(NnAdamW, EnsembleStepEqualsPerMemberSteps) {
  const MlpConfig cfg{{3, 4, 1}};
  Ensemble ens(cfg, 2, 1);
  Mlp a = ens.member(0), b = ens.member(1);
  const Matrix x = Matrix::Random(3, 5);
  ens.forward(x, false);
  ens.backward(Matrix::Ones(1, 5));
  a.forward(x, false);
  a.backward(Matrix::Constant(1, 5, 0.5f));
  b.forward(x, false);
  b.backward(Matrix::Constant(1, 5, 0.5f));
  AdamW all({}, ens.numParams()), oa({}, a.numParams()), ob({}, b.numParams());
  all.step(ens);
  oa.step(a);
  ob.step(b);
  EXPECT_LT((ens.member(0).params() - a.params()).cwiseAbs().maxCoeff(), 1e-7f);
  EXPECT_LT((ens.member(1).params() - b.params()).cwiseAbs().maxCoeff(), 1e-7f);
}

TEST(NnAdamW, SizeMismatchIsAnError) {
  AdamW opt({}, 3);
  Vector t(4), g(4);
  EXPECT_THROW(opt.step(t, g), Error);
}

}  // namespace
}  // namespace prec::nn
