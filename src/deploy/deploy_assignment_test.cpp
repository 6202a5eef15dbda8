#include "deploy/assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "nn/rng.h"
#include "util/error.h"

namespace prec::deploy {
namespace {

constexpr int kFeatures = 4, kT = 3, kSegments = 40;

learning::FeatureCache randomPool(std::uint64_t seed) {
  learning::FeatureCache pool;
  pool.segmentLength = kT;
  pool.features.resize(kFeatures, kSegments * kT);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 2.0f);
  for (nn::Index i = 0; i < pool.features.size(); ++i) pool.features.data()[i] = normal(rng);
  for (int s = 0; s < kSegments; ++s) pool.segmentStarts.push_back(s * kT);
  return pool;
}

std::vector<nn::Ensemble> randomHeads(int k, std::uint64_t seed, int members = 3) {
  nn::MlpConfig shape;
  shape.sizes = {kFeatures, 8, 1};
  shape.outputGain = 4.0;  // confident heads, so clusters disagree visibly
  std::vector<nn::Ensemble> heads;
  for (int c = 0; c < k; ++c) heads.emplace_back(shape, members, nn::deriveSeed(seed, c));
  return heads;
}

// Labels a user of cluster `c` gives: each of the first `count` segments `repeats` times, good
// with cluster c's probability sigmoid(score) (one-member heads, so that probability is exactly
// the one the E-step's likelihood uses, and cluster c maximises the expected likelihood).
UserLabels labelsOfCluster(std::vector<nn::Ensemble>& heads, const learning::FeatureCache& pool,
                           int c, int count, int repeats = 1, std::uint64_t seed = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  UserLabels out;
  for (int r = 0; r < repeats; ++r)
    for (int s = 0; s < count; ++s) {
      const nn::Matrix x = pool.features.middleCols(s * kT, kT);
      const double p_good = 1.0 / (1.0 + std::exp(-heads[c].forward(x, false).mean()));
      out.segment.push_back(s);
      out.value.push_back(uniform(rng) < p_good ? 1.0f : 0.0f);
    }
  return out;
}

TEST(ClusterAssigner, UserLabellingLikeAClusterIsAssignedToIt) {
  auto heads = randomHeads(3, 7, 1);
  const auto pool = randomPool(1);
  ClusterAssigner assigner(heads, pool);
  for (int c = 0; c < 3; ++c) {
    const NewUserAssignment a =
        assigner.assign(labelsOfCluster(heads, pool, c, kSegments, 5, c), 5, 0);
    EXPECT_EQ(a.e_step.cluster, c);
    EXPECT_GT(a.confidence, 0.5);
    EXPECT_NEAR(a.e_step.gamma.sum(), 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(a.confidence, a.e_step.gamma.maxCoeff());
    EXPECT_EQ(a.labels_used, 5 * kSegments);
    EXPECT_TRUE(a.suggested.empty());
  }
}

TEST(ClusterAssigner, IdenticalHeadsGainNothingAndStayUncertain) {
  auto heads = randomHeads(1, 3);
  heads.push_back(heads[0]);  // two clusters, one head
  ClusterAssigner assigner(heads, randomPool(2));
  const NewUserAssignment a = assigner.assign({{0, 1, 2, 3, 4}, {1, 0, 1, 0, 0.5f}}, 1, 3);
  EXPECT_NEAR(a.e_step.gamma[0], 0.5, 1e-9);
  EXPECT_NEAR(a.confidence, 0.5, 1e-9);
  // Nothing to learn anywhere: the suggestions are the lowest unlabelled rows (ties).
  EXPECT_EQ(a.suggested, (std::vector<std::int64_t>{5, 6, 7}));
}

TEST(ClusterAssigner, SuggestionsSkipLabelledSegmentsAndPreferDisagreement) {
  auto heads = randomHeads(2, 11);
  const auto pool = randomPool(4);
  ClusterAssigner assigner(heads, pool);
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(2, 0.5);
  const std::vector<std::int64_t> labelled = {0, 1, 2};
  const auto best = assigner.suggestSegments(uniform, labelled, kSegments);
  EXPECT_EQ(best.size(), static_cast<std::size_t>(kSegments - 3));  // all unlabelled, once
  for (std::int64_t s : labelled) EXPECT_EQ(std::count(best.begin(), best.end(), s), 0);
  // The top segment is one where the two clusters' mean logits have opposite signs, if any
  // exists; and it splits them further than the last-ranked one.
  auto meanLogit = [&](int c, std::int64_t s) {
    const nn::Matrix x = pool.features.middleCols(s * kT, kT);
    return heads[c].forward(x, false).mean();
  };
  const auto gap = [&](std::int64_t s) { return std::abs(meanLogit(0, s) - meanLogit(1, s)); };
  EXPECT_GT(gap(best.front()), gap(best.back()));
  // A confident posterior gains less from any segment than the uniform one does from the best.
  const NewUserAssignment a = assigner.assign(labelsOfCluster(heads, pool, 0, 30), 1, 1);
  ASSERT_EQ(a.suggested.size(), 1u);
  EXPECT_GE(a.suggested.front(), 30);  // never a labelled one
}

TEST(ClusterAssigner, BadInputNamesTheFieldAndValue) {
  auto heads = randomHeads(2, 5);
  ClusterAssigner assigner(heads, randomPool(3));
  try {
    assigner.assign({{0, 1, 2}, {1, 0, 1}}, 5, 0);
    FAIL() << "too few labels accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels: 3, needs at least 5"), std::string::npos)
        << e.what();
  }
  try {
    assigner.assign({{0, 99}, {1, 0}}, 1, 0);
    FAIL() << "segment outside the pool accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels[1].segment: 99"), std::string::npos) << e.what();
  }
  try {
    assigner.assign({{0, 1}, {1, 0.25f}}, 1, 0);
    FAIL() << "value 0.25 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels[1].value: 0.25"), std::string::npos) << e.what();
  }
  EXPECT_THROW(assigner.assign({{0, 1}, {1}}, 1, 0), Error);
  EXPECT_THROW(ClusterAssigner({}, randomPool(3)), Error);
}

TEST(ClusterMap, EmbeddingSeparatesClustersAndSimplexCorners) {
  Eigen::MatrixXd log_lik(4, 3);
  log_lik << 0, -20, -20,  //
      0, -21, -19,         //
      -20, 0, -20,         //
      -20, -20, 0;
  const Eigen::MatrixXd xy = embedUsers(log_lik);
  ASSERT_EQ(xy.rows(), 4);
  ASSERT_EQ(xy.cols(), 2);
  EXPECT_NEAR((xy.row(0) - xy.row(1)).norm(), 0.0, 1e-6);  // same cluster, same place
  EXPECT_GT((xy.row(0) - xy.row(2)).norm(), 0.5);
  EXPECT_GT((xy.row(2) - xy.row(3)).norm(), 0.5);
  EXPECT_EQ(embedUsers(Eigen::MatrixXd::Zero(3, 1)), Eigen::MatrixXd::Zero(3, 2));

  EXPECT_TRUE(simplexPoint(1, 0, 0).isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(simplexPoint(0, 1, 0).isApprox(Eigen::Vector2d(1, 0)));
  EXPECT_TRUE(simplexPoint(0, 0, 1).isApprox(Eigen::Vector2d(0.5, std::sqrt(3.0) / 2)));
  EXPECT_THROW(simplexPoint(-0.1, 0.6, 0.5), Error);
}

}  // namespace
}  // namespace prec::deploy
