// The IQL losses against central finite differences in double (nn/gradcheck.h), and the
// tanh-Gaussian log-prob against the density it claims to be (it integrates to 1 over the
// action interval, and matches a direct change of variables).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nn/gradcheck.h"
#include "policy/iql.h"

namespace prec::policy {
namespace {

using MatrixD = nn::MatrixT<double>;

MatrixD randomMatrix(int rows, int cols, std::uint64_t seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  MatrixD m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  return m;
}

TEST(IqlLosses, ExpectileGradientMatchesFiniteDifferences) {
  const int n = 9;
  const MatrixD target = randomMatrix(1, n, 1, -2, 2);
  Eigen::VectorXd v = randomMatrix(n, 1, 2, -2, 2);
  for (const double tau : {0.7, 0.5, 0.9}) {
    MatrixD dv(1, n);
    const auto f = [&](const Eigen::VectorXd& x) {
      MatrixD scratch(1, n);
      return expectileLoss<double>(target, x.transpose(), tau, scratch);
    };
    expectileLoss<double>(target, v.transpose(), tau, dv);
    const Eigen::VectorXd analytic = dv.transpose();
    const nn::GradCheckResult r = nn::checkGradient(f, v, analytic);
    EXPECT_LT(r.maxRelError, 1e-6) << "tau " << tau << " worst " << r.worst;
  }
}

TEST(IqlLosses, ExpectileWeighsPositiveAndNegativeErrorsByTau) {
  // u = +1 weighs tau, u = -1 weighs 1 - tau: L = (0.7 + 0.3) / 2.
  MatrixD target(1, 2), v(1, 2), dv(1, 2);
  target << 1, -1;
  v << 0, 0;
  EXPECT_NEAR(expectileLoss<double>(target, v, 0.7, dv), 0.5, 1e-12);
  EXPECT_NEAR(dv(0, 0), -0.7, 1e-12);  // -2 tau u / n
  EXPECT_NEAR(dv(0, 1), 0.3, 1e-12);
}

TEST(IqlLosses, TwinQGradientMatchesFiniteDifferences) {
  const int n = 7;
  const MatrixD y = randomMatrix(1, n, 3, -3, 3);
  Eigen::VectorXd q = randomMatrix(2 * n, 1, 4, -3, 3);  // q1 then q2
  const auto f = [&](const Eigen::VectorXd& x) {
    MatrixD d1(1, n), d2(1, n);
    return twinQLoss<double>(x.head(n).transpose(), x.tail(n).transpose(), y, d1, d2);
  };
  MatrixD d1(1, n), d2(1, n);
  const double loss = twinQLoss<double>(q.head(n).transpose(), q.tail(n).transpose(), y, d1, d2);
  Eigen::VectorXd analytic(2 * n);
  analytic << d1.transpose(), d2.transpose();
  const nn::GradCheckResult r = nn::checkGradient(f, q, analytic);
  EXPECT_LT(r.maxRelError, 1e-6) << "worst " << r.worst;
  const double mse1 = (q.head(n).transpose() - y).squaredNorm() / n;
  const double mse2 = (q.tail(n).transpose() - y).squaredNorm() / n;
  EXPECT_NEAR(loss, 0.5 * (mse1 + mse2), 1e-12);
}

// Actions inside, near and at the bounds: +-1 exactly (atanh would be inf), within eps of
// them (clipped) and just inside the clip (not clipped).
MatrixD edgeActions(int act, int n) {
  MatrixD a = randomMatrix(act, n, 5, -0.9, 0.9);
  const double edge[] = {1.0, -1.0, 0.99999, -0.9995, 0.998, -0.998};
  for (int k = 0; k < 6 && k < a.size(); ++k) a.data()[k] = edge[k];
  return a;
}

TEST(IqlLosses, AwrGradientMatchesFiniteDifferencesIncludingActionsNearTheBounds) {
  const int act = 3, n = 6;
  const double lo = -5, hi = 2;
  const MatrixD actions = edgeActions(act, n);
  // Moderate scales keep the finite differences well conditioned (the loss stays O(10)).
  const MatrixD weights = randomMatrix(1, n, 6, 0.1, 5);
  MatrixD outM(2 * act, n);
  outM.topRows(act) = randomMatrix(act, n, 7, -1.5, 1.5);
  outM.bottomRows(act) = randomMatrix(act, n, 8, -1, 1);  // log std inside the clamp
  // One log std above the clamp: no gradient through it. (Below the clamp, std = e^-5 would
  // make the loss ~1e5 and the finite differences ill-conditioned.)
  outM(act, 0) = 3;
  Eigen::VectorXd theta = Eigen::Map<Eigen::VectorXd>(outM.data(), outM.size());
  const auto f = [&](const Eigen::VectorXd& x) {
    MatrixD scratch(2 * act, n);
    return awrLoss<double>(Eigen::Map<const MatrixD>(x.data(), 2 * act, n), actions, weights, lo,
                           hi, scratch);
  };
  MatrixD dOut(2 * act, n);
  const double loss = awrLoss<double>(outM, actions, weights, lo, hi, dOut);
  ASSERT_TRUE(std::isfinite(loss));
  ASSERT_TRUE(dOut.allFinite());
  EXPECT_EQ(dOut(act, 0), 0.0);
  const Eigen::VectorXd analytic = Eigen::Map<const Eigen::VectorXd>(dOut.data(), dOut.size());
  const nn::GradCheckResult r = nn::checkGradient(f, theta, analytic);
  EXPECT_LT(r.maxRelError, 1e-6) << "worst entry " << r.worst << " analytic " << analytic[r.worst]
                                 << " abs error " << r.maxAbsError;

  // The loss is -mean(w log pi) with the log-prob function's values.
  MatrixD logp(1, n);
  tanhGaussianLogProb<double>(outM, actions, lo, hi, logp);
  EXPECT_NEAR(loss, -(weights.array() * logp.array()).mean(), 1e-9 * std::abs(loss));
}

TEST(IqlLosses, LogProbGradientMatchesFiniteDifferencesNearTheBounds) {
  // d(sum log pi)/d(out) is -n x the AWR gradient at unit weights; check it on its own.
  const int act = 2, n = 3;
  const MatrixD actions = edgeActions(act, n);
  MatrixD outM(2 * act, n);
  outM.topRows(act) = randomMatrix(act, n, 9, -2, 2);
  outM.bottomRows(act) = randomMatrix(act, n, 10, -2, 0.5);
  Eigen::VectorXd theta = Eigen::Map<Eigen::VectorXd>(outM.data(), outM.size());
  const auto f = [&](const Eigen::VectorXd& x) {
    MatrixD logp(1, n);
    tanhGaussianLogProb<double>(Eigen::Map<const MatrixD>(x.data(), 2 * act, n), actions, -5, 2,
                                logp);
    return logp.sum();
  };
  MatrixD dOut(2 * act, n);
  awrLoss<double>(outM, actions, MatrixD::Ones(1, n), -5, 2, dOut);
  const Eigen::VectorXd analytic =
      -double(n) * Eigen::Map<const Eigen::VectorXd>(dOut.data(), dOut.size());
  const nn::GradCheckResult r = nn::checkGradient(f, theta, analytic);
  EXPECT_LT(r.maxRelError, 1e-6) << "worst entry " << r.worst;
}

TEST(IqlLosses, LogProbIsTheDensityOfTanhOfAGaussian) {
  // 1-D: mu 0.3, std 0.5. Integrated over (-1, 1) the density is 1 (the mass beyond the
  // clip at +-(1 - eps), |u| > 3.8, is ~1e-8); without the log(1 - a^2) term it is not.
  const double mu = 0.3, logStd = std::log(0.5);
  const int points = 200001;
  const double lim = 1.0 - kActionEps;
  MatrixD out(2, points), a(1, points), logp(1, points);
  for (int j = 0; j < points; ++j) {
    out(0, j) = mu;
    out(1, j) = logStd;
    a(0, j) = -lim + 2.0 * lim * j / (points - 1);
  }
  tanhGaussianLogProb<double>(out, a, -5, 2, logp);
  const double h = 2.0 * lim / (points - 1);
  double integral = 0;
  for (int j = 0; j < points; ++j)
    integral += (j == 0 || j == points - 1 ? 0.5 : 1.0) * std::exp(logp(0, j)) * h;
  EXPECT_NEAR(integral, 1.0, 1e-5);

  // One point by hand: p(a) = N(atanh a; mu, std) / (1 - a^2).
  MatrixD one(2, 1), a1(1, 1), lp(1, 1);
  one << mu, logStd;
  a1 << 0.5;
  tanhGaussianLogProb<double>(one, a1, -5, 2, lp);
  const double u = std::atanh(0.5), s = 0.5;
  const double density =
      std::exp(-0.5 * (u - mu) * (u - mu) / (s * s)) / (s * std::sqrt(2 * M_PI)) / (1 - 0.25);
  EXPECT_NEAR(lp(0, 0), std::log(density), 1e-12);
}

TEST(IqlLosses, ActionsAtTheBoundsAreClippedNotInfinite) {
  MatrixD out(2, 2), a(1, 2), lp(1, 2);
  out << 0, 0, 0, 0;
  a << 1.0, 1.0 - kActionEps;
  tanhGaussianLogProb<double>(out, a, -5, 2, lp);
  ASSERT_TRUE(lp.allFinite());
  EXPECT_EQ(lp(0, 0), lp(0, 1));  // +1 is read as 1 - eps
}

}  // namespace
}  // namespace prec::policy
