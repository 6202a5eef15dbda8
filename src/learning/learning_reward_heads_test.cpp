// The omega-weighted M-step of the reward heads: a user weighted 0 adds nothing, a user weighted
// nu adds nu times its gradient (the AdamW step itself is scale-free, so proportionality is
// checked on the gradient of the first full-batch step), and the float path (features read in
// place) agrees with the double path (features gathered into a copy), and the members train and
// score alike on any number of threads, and a hard partition trains its members on their own
// segments alone, with the full pass's gradient.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "learning/reward_heads.h"
#include "learning/synthetic_labels_test_support.h"
#include "nn/blas.h"
#include "util/error.h"

namespace prec::learning {
namespace {

// Small heads; dropout on by default (its masks are seeded, so runs with the same seed drop
// alike).
RewardHeadConfig smallHeads(int batch, double dropout = 0.1) {
  RewardHeadConfig c;
  c.ensemble = 2;
  c.hidden = {8, 8};
  c.dropout = dropout;
  c.lr = 1e-3;
  c.weight_decay = 0.0;
  c.batch = batch;
  return c;
}

// Two users in two groups (user 0 and user 1), 15 labels each.
SyntheticSet twoUsers() {
  SyntheticSpec spec;
  spec.users = 2;
  spec.labels_per_user = 15;
  spec.groups = 2;
  spec.segments = 30;
  spec.segment_length = 4;
  spec.feature_dim = 6;
  spec.seed = 3;
  return makeSyntheticSet(spec);
}

constexpr std::uint64_t kHeadSeed = 17, kEpochSeed = 5;

// Users in three groups.
SyntheticSet threeGroups(int users, int labels_per_user, int segments, int segment_length,
                         int feature_dim, std::uint64_t seed) {
  SyntheticSpec spec;
  spec.users = users;
  spec.labels_per_user = labels_per_user;
  spec.groups = 3;
  spec.segments = segments;
  spec.segment_length = segment_length;
  spec.feature_dim = feature_dim;
  spec.seed = seed;
  return makeSyntheticSet(spec);
}

// The gradient of every member of cluster k after one full-batch epoch under omega, stacked.
// Without dropout: a member passes only its weighted segments through its net, so with dropout
// the masks of a batch depend on which segments carry weight.
Eigen::VectorXd firstStepGradient(const SyntheticSet& s, const Eigen::MatrixXd& omega, int k) {
  RewardHeadsT<double> heads(smallHeads(0, /*dropout=*/0.0), s.data.featureDim(), int(omega.cols()),
                             kHeadSeed);
  heads.trainEpoch(s.data, omega, kEpochSeed);
  const nn::EnsembleT<double>& head = heads.head(k);
  Eigen::VectorXd g(head.numParams());
  Eigen::Index at = 0;
  for (int e = 0; e < head.size(); ++e) {
    g.segment(at, head.member(e).numParams()) = head.member(e).grads();
    at += head.member(e).numParams();
  }
  return g;
}

Eigen::VectorXd paramsOf(const nn::EnsembleT<double>& head) {
  Eigen::VectorXd p(head.numParams());
  Eigen::Index at = 0;
  for (int e = 0; e < head.size(); ++e) {
    p.segment(at, head.member(e).numParams()) = head.member(e).params();
    at += head.member(e).numParams();
  }
  return p;
}

TEST(RewardHeadsMStep, ClusterWeightedZeroDoesNotMove) {
  const SyntheticSet s = twoUsers();
  RewardHeadsT<double> heads(smallHeads(8), s.data.featureDim(), 2, kHeadSeed);
  const Eigen::VectorXd before0 = paramsOf(heads.head(0)), before1 = paramsOf(heads.head(1));
  Eigen::MatrixXd omega(2, 2);
  omega << 1, 0,  // cluster 1 sees every user with weight 0
      1, 0;
  for (int epoch = 0; epoch < 3; ++epoch) heads.trainEpoch(s.data, omega, kEpochSeed + epoch);
  EXPECT_EQ(paramsOf(heads.head(1)), before1);
  EXPECT_GT((paramsOf(heads.head(0)) - before0).norm(), 1e-4);
}

TEST(RewardHeadsMStep, UserWeightedZeroAddsNothing) {
  const SyntheticSet s = twoUsers();
  Eigen::MatrixXd only0(2, 1), both(2, 1);
  only0 << 1, 0;
  both << 1, 1;
  const Eigen::VectorXd g_only0 = firstStepGradient(s, only0, 0);
  const Eigen::VectorXd g_both = firstStepGradient(s, both, 0);
  ASSERT_GT(g_only0.norm(), 0.0);
  // User 1's labels are in the batch but weigh nothing: the gradient is user 0's alone.
  Eigen::MatrixXd only1(2, 1);
  only1 << 0, 1;
  const Eigen::VectorXd g_only1 = firstStepGradient(s, only1, 0);
  EXPECT_LE((g_both - g_only0 - g_only1).norm(), 1e-12 * g_both.norm());
  EXPECT_GT((g_both - g_only0).norm(), 1e-3 * g_both.norm());  // user 1 does count at weight 1
}

TEST(RewardHeadsMStep, GradientScalesWithTheLeakyWeight) {
  const SyntheticSet s = twoUsers();
  Eigen::MatrixXd e0(2, 1), e1(2, 1);
  e0 << 1, 0;
  e1 << 0, 1;
  const Eigen::VectorXd g0 = firstStepGradient(s, e0, 0), g1 = firstStepGradient(s, e1, 0);
  for (const double nu : {0.05, 0.3, 2.0}) {
    Eigen::MatrixXd scaled(2, 1), leaky(2, 1);
    scaled << 0, nu;
    leaky << 1, nu;
    const Eigen::VectorXd g_scaled = firstStepGradient(s, scaled, 0);
    EXPECT_LE((g_scaled - nu * g1).norm(), 1e-12 * nu * g1.norm()) << "nu " << nu;
    const Eigen::VectorXd g_leaky = firstStepGradient(s, leaky, 0);
    EXPECT_LE((g_leaky - g0 - nu * g1).norm(), 1e-12 * g_leaky.norm()) << "nu " << nu;
  }
}

TEST(RewardHeadsMStep, OmegaShapeIsChecked) {
  const SyntheticSet s = twoUsers();
  RewardHeadsT<double> heads(smallHeads(8), s.data.featureDim(), 2, kHeadSeed);
  EXPECT_THROW(heads.trainEpoch(s.data, Eigen::MatrixXd::Ones(2, 3), 0), Error);
  EXPECT_THROW(heads.trainEpoch(s.data, Eigen::MatrixXd::Ones(3, 2), 0), Error);
}

// The float heads read the feature cache in place; the double heads gather a copy. Same seed,
// same data: the scores agree to float precision before training and stay close after a few
// minibatch epochs of the leaky M-step.
TEST(RewardHeadsPrecision, FloatAndDoubleAgree) {
  const SyntheticSet s = twoUsers();
  const RewardHeadConfig config = smallHeads(8);
  RewardHeadsT<float> f(config, s.data.featureDim(), 2, kHeadSeed);
  RewardHeadsT<double> d(config, s.data.featureDim(), 2, kHeadSeed);
  const Eigen::MatrixXd f0 = f.segmentScores(s.data), d0 = d.segmentScores(s.data);
  ASSERT_EQ(f0.rows(), 4);
  ASSERT_EQ(f0.cols(), s.data.numSegments());
  EXPECT_LE((f0 - d0).cwiseAbs().maxCoeff(), 1e-5 * (1 + d0.cwiseAbs().maxCoeff()));

  Eigen::MatrixXd omega(2, 2);
  omega << 1, 0.05, 0.05, 1;
  double loss_f = 0, loss_d = 0;
  for (int epoch = 0; epoch < 3; ++epoch) {
    loss_f = f.trainEpoch(s.data, omega, kEpochSeed + epoch);
    loss_d = d.trainEpoch(s.data, omega, kEpochSeed + epoch);
  }
  EXPECT_NEAR(loss_f, loss_d, 1e-4 * std::fabs(loss_d));
  const Eigen::MatrixXd ll_f = f.userLogLikelihood(s.data), ll_d = d.userLogLikelihood(s.data);
  EXPECT_LE((ll_f - ll_d).cwiseAbs().maxCoeff(), 1e-4 * ll_d.cwiseAbs().maxCoeff());
  // Training moved the heads, so the agreement above is not just that of the initial weights.
  EXPECT_GT((d.segmentScores(s.data) - d0).cwiseAbs().maxCoeff(), 1e-3);
}

// The members are independent, so spreading them over threads changes nothing: after two
// epochs on 2 and 4 member threads (per label and by segment) every parameter, the returned
// loss and every log-likelihood are bit for bit those of one member thread on one BLAS thread
// (the member threads run one BLAS thread each; OpenBLAS on two threads splits some sums, so
// it rounds differently), and OpenBLAS's own thread count is back to what it was.
TEST(RewardHeadsWorkers, EveryThreadCountTrainsAndScoresAlike) {
  const SyntheticSet s = threeGroups(/*users=*/6, /*labels_per_user=*/40, /*segments=*/60,
                                     /*segment_length=*/10, /*feature_dim=*/24, /*seed=*/9);
  Eigen::MatrixXd omega = Eigen::MatrixXd::Constant(6, 3, 0.05);
  for (int u = 0; u < 6; ++u) omega(u, s.group[u]) = 1.0;
  for (SegmentAggregation aggregate : {SegmentAggregation::kNone, SegmentAggregation::kSegments}) {
    RewardHeadConfig config = smallHeads(32);
    config.ensemble = 3;
    config.hidden = {48, 48};
    config.aggregate = aggregate;
    std::vector<Eigen::VectorXf> reference;
    double reference_loss = 0;
    Eigen::MatrixXd reference_ll;
    for (int workers : {1, 2, 4}) {
      config.workers = workers;
      RewardHeads heads(config, s.data.featureDim(), 3, kHeadSeed);
      const int blas_before = nn::blasThreads();
      std::optional<nn::ScopedBlasThreads> one_blas_thread;
      if (workers == 1) one_blas_thread.emplace(1);
      double loss = 0;
      for (int epoch = 0; epoch < 2; ++epoch)
        loss = heads.trainEpoch(s.data, omega, kEpochSeed + epoch);
      const Eigen::MatrixXd ll = heads.userLogLikelihood(s.data);
      one_blas_thread.reset();
      EXPECT_EQ(nn::blasThreads(), blas_before) << workers << " workers";
      std::vector<Eigen::VectorXf> params;
      for (int k = 0; k < 3; ++k)
        for (int e = 0; e < 3; ++e) params.push_back(heads.head(k).member(e).params());
      if (workers == 1) {
        reference = params;
        reference_loss = loss;
        reference_ll = ll;
        continue;
      }
      for (std::size_t i = 0; i < params.size(); ++i)
        EXPECT_TRUE(params[i] == reference[i]) << "member " << i << ", " << workers << " workers";
      EXPECT_EQ(loss, reference_loss) << workers << " workers";
      EXPECT_TRUE(ll == reference_ll) << workers << " workers";
    }
    // Training moved the heads away from their initial weights.
    RewardHeads fresh(config, s.data.featureDim(), 3, kHeadSeed);
    EXPECT_FALSE(fresh.head(0).member(0).params() == reference[0]);
  }
}

// Under a hard partition (nu = 0) a member passes only the segments its cluster's users
// labelled. The reference is the full pass over every column: the same omega with its zeros
// replaced by 1e-30, whose labels then go through every net but add nothing a double can hold.
// From the same parameters both give every member the same gradient, per label and by segment,
// at one and at two member threads; by segment the full batch spans two passes of at most 256
// segments, so the second pass adds to the first's gradient. (Compared on one full-batch step:
// over many steps the
// 1e-30 labels give AdamW's scale-free update a nonzero step on parameters whose gradient is
// otherwise exactly 0, which can open a ReLU that stays shut in the skipping pass.)
TEST(RewardHeadsMStep, HardPartitionSkipsUnweightedSegmentsWithTheSameGradient) {
  const SyntheticSet s = threeGroups(/*users=*/9, /*labels_per_user=*/60, /*segments=*/600,
                                     /*segment_length=*/6, /*feature_dim=*/12, /*seed=*/21);
  std::vector<bool> labelled(600, false);
  for (int m = 0; m < s.data.numLabels(); ++m) labelled[s.data.segment[m]] = true;
  ASSERT_GT(std::count(labelled.begin(), labelled.end(), true), 256);
  Eigen::MatrixXd hard = Eigen::MatrixXd::Zero(9, 3);
  for (int u = 0; u < 9; ++u) hard(u, s.group[u]) = 1.0;
  const Eigen::MatrixXd full = (hard.array() == 0).select(1e-30, hard);
  for (SegmentAggregation aggregate : {SegmentAggregation::kNone, SegmentAggregation::kSegments}) {
    for (int workers : {1, 2}) {
      RewardHeadConfig config = smallHeads(0, /*dropout=*/0.0);
      config.aggregate = aggregate;
      config.workers = workers;
      RewardHeadsT<double> skipping(config, s.data.featureDim(), 3, kHeadSeed);
      RewardHeadsT<double> reference(config, s.data.featureDim(), 3, kHeadSeed);
      const double loss_skipping = skipping.trainEpoch(s.data, hard, kEpochSeed);
      const double loss_reference = reference.trainEpoch(s.data, full, kEpochSeed);
      const std::string where =
          std::string(aggregate == SegmentAggregation::kNone ? "per label" : "by segment") + ", " +
          std::to_string(workers) + " workers";
      EXPECT_NEAR(loss_skipping, loss_reference, 1e-12 * std::abs(loss_reference)) << where;
      for (int k = 0; k < 3; ++k)
        for (int e = 0; e < config.ensemble; ++e) {
          const Eigen::VectorXd a = skipping.head(k).member(e).grads();
          const Eigen::VectorXd b = reference.head(k).member(e).grads();
          ASSERT_GT(b.norm(), 1e-3) << where;
          EXPECT_LE((a - b).norm(), 1e-12 * b.norm())
              << where << ", cluster " << k << " member " << e;
        }
    }
  }
}

}  // namespace
}  // namespace prec::learning
