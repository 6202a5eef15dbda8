// The reward heads' optional trainable encoder (HeadEncoderConfig, PREC-noSPR's path): its
// gradient, and the members' through it, against finite differences of the M-step loss in
// double precision on both M-step paths; it is seeded, sits in front of every head, and leaky
// EM moves its weights while heads without one are built as before.
#include <gtest/gtest.h>

#include "learning/leaky_em.h"
#include "learning/learning_test_config.h"
#include "learning/reward_heads.h"
#include "learning/synthetic_labels_test_support.h"
#include "nn/gradcheck.h"

namespace prec::learning {
namespace {

constexpr int kClusters = 2;
constexpr std::uint64_t kHeadSeed = 11, kEpochSeed = 4;

SyntheticSet smallSet() {
  SyntheticSpec spec;
  spec.users = 4;
  spec.labels_per_user = 6;
  spec.segments = 10;
  spec.segment_length = 3;
  spec.feature_dim = 5;
  spec.seed = 9;
  return makeSyntheticSet(spec);
}

// Small heads with a small encoder; dropout off, full batch and lr 0 so an epoch is one
// forward and backward that leaves every parameter where it was.
RewardHeadConfig frozenStepConfig(SegmentAggregation aggregate) {
  RewardHeadConfig c;
  c.ensemble = 2;
  c.hidden = {4};
  c.dropout = 0;
  c.lr = 0;
  c.weight_decay = 0;
  c.batch = 0;
  c.aggregate = aggregate;
  c.encoder = {{6}, 3, 0.0};
  return c;
}

// Leaky weights with a user at weight 0 in one cluster.
Eigen::MatrixXd omega() {
  Eigen::MatrixXd w(4, kClusters);
  w << 1, 0.3, 0.3, 1, 1, 0, 0.3, 1;
  return w;
}

// The M-step objective: the member-mean loss of each cluster, summed over clusters. An epoch
// returns the mean over clusters and members.
double objective(RewardHeadsT<double>& heads, const SyntheticSet& s) {
  return kClusters * heads.trainEpoch(s.data, omega(), kEpochSeed);
}

class HeadEncoderGradient : public ::testing::TestWithParam<SegmentAggregation> {};

TEST_P(HeadEncoderGradient, MatchesFiniteDifferences) {
  const SyntheticSet s = smallSet();
  RewardHeadsT<double> heads(frozenStepConfig(GetParam()), s.data.featureDim(), kClusters,
                             kHeadSeed);
  ASSERT_TRUE(heads.hasEncoder());
  objective(heads, s);
  const Eigen::VectorXd encoder_grad = heads.encoder().grads();
  const Eigen::VectorXd member_grad = heads.head(1).member(0).grads();
  ASSERT_GT(encoder_grad.norm(), 1e-6);

  Eigen::VectorXd theta = heads.encoder().params();
  const nn::GradCheckResult enc = nn::checkGradient(
      [&](const Eigen::VectorXd& p) {
        heads.encoder().params() = p;
        return objective(heads, s);
      },
      theta, encoder_grad);
  heads.encoder().params() = theta;
  EXPECT_LT(enc.maxRelError, 1e-6) << "worst parameter " << enc.worst;

  // A member trains on its own loss: its gradient is E times the objective's.
  Eigen::VectorXd member = heads.head(1).member(0).params();
  const nn::GradCheckResult mem = nn::checkGradient(
      [&](const Eigen::VectorXd& p) {
        heads.head(1).member(0).params() = p;
        return 2.0 * objective(heads, s);
      },
      member, member_grad);
  EXPECT_LT(mem.maxRelError, 1e-6) << "worst parameter " << mem.worst;

  // The check sees a wrong scale: the gradient of one member's share is caught.
  Eigen::VectorXd again = heads.encoder().params();
  const nn::GradCheckResult wrong = nn::checkGradient(
      [&](const Eigen::VectorXd& p) {
        heads.encoder().params() = p;
        return objective(heads, s);
      },
      again, 0.5 * encoder_grad);
  EXPECT_GT(wrong.maxRelError, 0.1);
}

INSTANTIATE_TEST_SUITE_P(BothMStepPaths, HeadEncoderGradient,
                         ::testing::Values(SegmentAggregation::kNone,
                                           SegmentAggregation::kSegments));

TEST(HeadEncoder, IsSeededAndSitsInFrontOfEveryHead) {
  const RewardHeadConfig c = frozenStepConfig(SegmentAggregation::kNone);
  RewardHeads a(c, 5, kClusters, kHeadSeed), b(c, 5, kClusters, kHeadSeed),
      other(c, 5, kClusters, kHeadSeed + 1);
  EXPECT_EQ(a.inputDim(), 5);
  EXPECT_EQ(a.encoder().config().sizes, (std::vector<int>{5, 6, 3}));
  for (int k = 0; k < kClusters; ++k) EXPECT_EQ(a.head(k).config().sizes.front(), 3);
  EXPECT_EQ(a.encoder().params(), b.encoder().params());
  EXPECT_NE(a.encoder().params(), other.encoder().params());
  // A step's reward is the head on the encoding.
  const nn::Matrix x = nn::Matrix::Random(5, 7);
  const nn::Matrix encoded = a.encoder().forward(x, false);
  EXPECT_TRUE(a.stepRewards(1, x).isApprox(a.head(1).forward(encoded, false)));
  // Without one, the heads read their input directly, as before.
  RewardHeadConfig plain = c;
  plain.encoder = {};
  RewardHeads p(plain, 5, kClusters, kHeadSeed);
  EXPECT_FALSE(p.hasEncoder());
  EXPECT_EQ(p.inputDim(), 5);
  EXPECT_EQ(p.head(0).config().sizes.front(), 5);
}

TEST(HeadEncoder, LeakyEmTrainsItsWeights) {
  const SyntheticSet s = makeSyntheticSet(groupRecoverySpec());
  RewardHeadConfig c = paperRewardHeads();
  c.hidden = {16, 16};
  c.batch = 64;
  c.encoder = {{32}, 8, 0.1};
  RewardHeads heads(c, s.data.featureDim(), 3, kHeadSeed);
  const nn::Vector before = heads.encoder().params();
  LeakyEmConfig em = paperLeakyEm();
  em.init_epochs = 2;
  em.iterations = 2;
  em.epochs_per_iteration = 1;
  std::vector<int> z0(s.data.num_users);
  for (int u = 0; u < s.data.num_users; ++u) z0[u] = u % 3;
  runLeakyEm(s.data, heads, z0, em);
  EXPECT_GT((heads.encoder().params() - before).norm(), 1e-3);
  // With every user at weight 0 there is no gradient, and (no weight decay) nothing moves.
  c.weight_decay = 0;
  RewardHeads idle(c, s.data.featureDim(), 3, kHeadSeed);
  const nn::Vector idle_before = idle.encoder().params();
  idle.trainEpoch(s.data, Eigen::MatrixXd::Zero(s.data.num_users, 3), kEpochSeed);
  EXPECT_EQ(idle.encoder().params(), idle_before);
}

}  // namespace
}  // namespace prec::learning
