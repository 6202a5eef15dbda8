// The full MLP and the ensemble: finite-difference checks (double) of parameter and input
// gradients with dropout on (fixed mask: the dropout stream is reseeded before each forward),
// seeded determinism, orthogonal initialisation and workspace reuse across batch sizes.
#include <gtest/gtest.h>

#include <random>

#include "nn/ensemble.h"
#include "nn/gradcheck.h"
#include "nn/init.h"
#include "nn/losses.h"
#include "nn/mlp.h"
#include "util/error.h"

namespace prec::nn {
namespace {

using Md = MatrixT<double>;
constexpr double kTol = 1e-6;
const MlpConfig kConfig{{4, 7, 6, 3}, 0.25};

Eigen::VectorXd flat(const Md& m) {
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

// Biases start at 0, so a unit whose inputs are all dropped sits exactly on the ReLU kink,
// where finite differences are meaningless. Random biases move every unit off it.
void randomBiases(MlpT<double>& net) {
  for (int l = 0; l < net.numLayers(); ++l) net.bias(l).setRandom();
}

// L = mse(net(x), target) with the dropout mask fixed by `maskSeed`.
template <typename Net>
double lossOf(Net& net, const Md& x, const Md& target, std::uint64_t maskSeed, Md* dOut) {
  if constexpr (std::is_same_v<Net, MlpT<double>>) {
    net.setDropoutSeed(maskSeed);
  } else {
    for (int m = 0; m < net.size(); ++m) net.member(m).setDropoutSeed(maskSeed + m);
  }
  const Md y = net.forward(x, true);
  Md d(y.rows(), y.cols());
  const double l = mseLoss<double>(y, target, d);
  if (dOut) *dOut = d;
  return l;
}

TEST(NnMlp, ParameterAndInputGradientsMatchFiniteDifferences) {
  MlpT<double> net(kConfig, 5);
  std::srand(21);
  randomBiases(net);
  const Md x = Md::Random(4, 6), target = Md::Random(3, 6);
  Md dOut;
  lossOf(net, x, target, 99, &dOut);
  const Md dx = net.backward(dOut, true);
  const Eigen::VectorXd analytic = net.grads();
  Eigen::VectorXd theta = net.params();
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        net.params() = t;
        return lossOf(net, x, target, 99, nullptr);
      },
      theta, analytic);
  EXPECT_LT(r.maxRelError, kTol) << "worst parameter " << r.worst;
  net.params() = theta;
  Eigen::VectorXd tx = flat(x);
  auto rx = checkGradient(
      [&](const Eigen::VectorXd& t) {
        return lossOf(net, Eigen::Map<const Md>(t.data(), 4, 6), target, 99, nullptr);
      },
      tx, flat(dx));
  EXPECT_LT(rx.maxRelError, kTol);
  // accumulate = true adds a second copy of the same gradient
  lossOf(net, x, target, 99, &dOut);
  net.backward(dOut, false, true);
  EXPECT_LT((net.grads() - 2 * analytic).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NnMlp, ChunkedPassesEqualOnePass) {
  MlpT<double> one(kConfig, 6), chunked = one;
  chunked.setChunk(3);  // 10 columns: chunks of 3, 3, 3, 1
  std::srand(23);
  const Md x = Md::Random(4, 10), target = Md::Random(3, 10);
  Md d1, d2;
  const double l1 = lossOf(one, x, target, 5, &d1), l2 = lossOf(chunked, x, target, 5, &d2);
  EXPECT_NEAR(l1, l2, 1e-14);  // same dropout masks, same outputs
  const Md g1 = one.backward(d1, true), g2 = chunked.backward(d2, true);
  EXPECT_LT((g1 - g2).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((one.grads() - chunked.grads()).cwiseAbs().maxCoeff(), 1e-13);
  chunked.backward(d2, false, true);  // accumulate across chunks on top of a previous gradient
  EXPECT_LT((2 * one.grads() - chunked.grads()).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(NnMlp, EnsembleGradientsMatchFiniteDifferences) {
  EnsembleT<double> ens(kConfig, 3, 8);
  std::srand(22);
  for (int m = 0; m < ens.size(); ++m) randomBiases(ens.member(m));
  const Md x = Md::Random(4, 5), target = Md::Random(3, 5);
  Md dOut;
  lossOf(ens, x, target, 50, &dOut);
  const Md dx = ens.backward(dOut, true);
  Eigen::VectorXd theta(ens.numParams()), analytic(ens.numParams());
  Index off = 0;
  for (int m = 0; m < ens.size(); ++m) {
    const Index n = ens.member(m).numParams();
    theta.segment(off, n) = ens.member(m).params();
    analytic.segment(off, n) = ens.member(m).grads();
    off += n;
  }
  auto r = checkGradient(
      [&](const Eigen::VectorXd& t) {
        Index o = 0;
        for (int m = 0; m < ens.size(); ++m) {
          const Index n = ens.member(m).numParams();
          ens.member(m).params() = t.segment(o, n);
          o += n;
        }
        return lossOf(ens, x, target, 50, nullptr);
      },
      theta, analytic);
  EXPECT_LT(r.maxRelError, kTol);
  Index o = 0;  // the check leaves the last parameter perturbed: restore all of them
  for (int m = 0; m < ens.size(); ++m) {
    ens.member(m).params() = theta.segment(o, ens.member(m).numParams());
    o += ens.member(m).numParams();
  }
  Eigen::VectorXd tx = flat(x);
  auto rx = checkGradient(
      [&](const Eigen::VectorXd& t) {
        return lossOf(ens, Eigen::Map<const Md>(t.data(), 4, 5), target, 50, nullptr);
      },
      tx, flat(dx));
  EXPECT_LT(rx.maxRelError, kTol);
}

TEST(NnMlp, EnsembleOutputIsTheMemberMean) {
  Ensemble ens(kConfig, 3, 1);
  const Matrix x = Matrix::Random(4, 10);
  const Matrix mean = ens.forward(x, false);
  Matrix expect = Matrix::Zero(3, 10);
  for (int m = 0; m < 3; ++m) expect += ens.member(m).forward(x, false);
  EXPECT_LT((mean - expect / 3.0f).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_NE(ens.member(0).params(), ens.member(1).params());  // members are distinct
}

TEST(NnMlp, SameSeedSameNetworkAndMasks) {
  Mlp a(kConfig, 3), b(kConfig, 3), c(kConfig, 4);
  EXPECT_EQ(a.params(), b.params());
  EXPECT_NE(a.params(), c.params());
  const Matrix x = Matrix::Random(4, 32);
  const Matrix ya = a.forward(x, true), yb = b.forward(x, true);
  EXPECT_EQ(ya, yb);
  const Matrix ya2 = a.forward(x, true);
  EXPECT_NE(ya, ya2);  // the dropout stream moves on between calls
  const Matrix e1 = a.forward(x, false), e2 = a.forward(x, false);
  EXPECT_EQ(e1, e2);  // evaluation mode is deterministic
}

TEST(NnMlp, OrthogonalInitIsOrthogonalWithGain) {
  std::mt19937_64 rng(1);
  Md wide(3, 8), tall(8, 3);
  orthogonalInit<double>(wide, 2.0, rng);
  orthogonalInit<double>(tall, 1.0, rng);
  EXPECT_LT((wide * wide.transpose() - 4.0 * Md::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((tall.transpose() * tall - Md::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NnMlp, WorkspacesAreReusedAcrossBatchSizes) {
  Mlp net(kConfig, 2);
  const Matrix x = Matrix::Random(4, 9);
  const Matrix full = net.forward(x, false);
  const Matrix part = net.forward(x.leftCols(4), false);  // smaller batch after a larger one
  EXPECT_LT((part - full.leftCols(4)).cwiseAbs().maxCoeff(), 1e-6f);
  const float* before = net.forward(x, false).data();
  const float* after = net.forward(x.leftCols(2), false).data();
  EXPECT_EQ(before, after);  // same buffer: no reallocation
}

TEST(NnMlp, ForwardNoCopyMatchesForwardAndItsGradients) {
  // Dropout on, a strided input block, several chunks: the no-copy path must see the same
  // input columns in forward and backward and give bit-identical outputs and gradients.
  Mlp a(MlpConfig{{4, 6, 5, 1}, 0.2}, 7), b(MlpConfig{{4, 6, 5, 1}, 0.2}, 7);
  a.setChunk(3);
  b.setChunk(3);
  const Matrix big = Matrix::Random(6, 11);
  const auto x = big.topRows(4);  // outer stride 6 > 4 rows
  const Matrix dOut = Matrix::Random(1, 11);
  const Matrix ya = a.forward(x, true);
  const Matrix yb = b.forwardNoCopy(x, true);
  EXPECT_EQ((ya - yb).cwiseAbs().maxCoeff(), 0.0f);
  const Matrix dxa = a.backward(dOut, true);
  const Matrix dxb = b.backward(dOut, true);
  EXPECT_EQ((a.grads() - b.grads()).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ((dxa - dxb).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT(a.grads().cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_THROW(b.forwardNoCopy(Matrix::Zero(5, 2), false), Error);
}

TEST(NnMlp, ShapeErrorsNameTheSizes) {
  Mlp net(kConfig, 2);
  try {
    net.forward(Matrix::Zero(5, 2), false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "mlp forward: input has 5 rows, the network takes 4");
  }
  net.forward(Matrix::Zero(4, 2), false);
  EXPECT_THROW(net.backward(Matrix::Zero(3, 3)), Error);
  EXPECT_THROW(Mlp(MlpConfig{{4, 0, 1}}, 1), Error);
  EXPECT_THROW(Mlp(MlpConfig{{4, 1}, 1.0}, 1), Error);
}

}  // namespace
}  // namespace prec::nn
