#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "data/label_io.h"
#include "users/labeler.h"
#include "users/preference_dists.h"
#include "users/scripted_users.h"
#include "users/users_test_support.h"
#include "util/error.h"

namespace prec::users {
namespace {

using testing::HopperSegment;

// Segment k has pitch 0.05 k, action 0.5, joint rates +-(0.5 + 0.25 k): with phi = 1/(1+raw)
// phi = (1 / (1 + 0.5 qd), 1 / (1 + 0.05 k), 1/3) in closed form.
std::vector<HopperSegment> handSegments(int n) {
  std::vector<HopperSegment> out;
  for (int k = 0; k < n; ++k) out.emplace_back(0.05 * k, 0.5, 0.5 + 0.25 * k);
  return out;
}

Eigen::Vector3d handPhi(int k) {
  const double qd = 0.5 + 0.25 * k;
  return {1.0 / (1.0 + 0.5 * qd), 1.0 / (1.0 + 0.05 * k), 1.0 / 3.0};
}

UsersConfig handConfig(int noise_level) {
  UsersConfig c = testing::repoUsersConfig("hopper", noise_level);
  c.descriptors = testing::unitParams("hopper");
  return c;
}

TEST(UsersLabeler, ScoreAndThresholdOnHandComputedSegment) {
  const HopperSegment seg(0.25, 0.5, 2.0);  // phi = (0.5, 0.8, 1/3)
  const Eigen::Vector3d phi = describe(testing::unitParams("hopper"), seg.view());
  EXPECT_NEAR(score({0.2, 0.3, 0.5}, phi), 0.1 + 0.24 + 0.5 / 3, 1e-6);
  EXPECT_EQ(cleanLabel(score({0.2, 0.3, 0.5}, phi), 0.5), 1.0f);  // 0.5067
  EXPECT_EQ(cleanLabel(score({0.5, 0.2, 0.3}, phi), 0.5), 1.0f);  // 0.51
  EXPECT_EQ(cleanLabel(score({0.1, 0.1, 0.8}, phi), 0.5), 0.0f);  // 0.3967
  EXPECT_EQ(cleanLabel(0.5, 0.5), 0.0f);                          // strictly greater
}

TEST(UsersSampling, CleanLabelsMatchHandComputedScores) {
  const data::Pool pool = testing::hopperPool(handSegments(20));
  SampleConfig spec = testing::paperSample();
  spec.users = 8;
  spec.labels_per_user = 10;
  spec.seed = 3;
  const SampledLabels out = sampleUsers(spec, pool, handConfig(0));
  ASSERT_EQ(out.labels.size(), 80u);
  int positives = 0;
  for (std::size_t i = 0; i < out.labels.size(); ++i) {
    const Eigen::Vector3d w = out.truth.w.row(out.labels.user[i]).transpose();
    const float y = w.dot(handPhi(static_cast<int>(out.labels.segment[i]))) > 0.5 ? 1.0f : 0.0f;
    EXPECT_EQ(out.truth.clean_value[i], y) << i;
    EXPECT_EQ(out.labels.value[i], y) << i;  // noise 0: the label is the clean one
    EXPECT_EQ(out.labels.weight[i], 1.0f);
    EXPECT_EQ(out.truth.noise_type[i], data::NoiseType::kNone);
    positives += y == 1.0f;
  }
  EXPECT_GT(positives, 0);  // the hand segments straddle eta
  EXPECT_LT(positives, 80);
}

TEST(UsersSampling, EachUserLabelsMDistinctSegmentsAndUsersDiffer) {
  const data::Pool pool = testing::hopperPool(handSegments(40));
  SampleConfig spec = testing::paperSample();
  spec.users = 6;
  spec.labels_per_user = 15;
  const SampledLabels out = sampleUsers(spec, pool, handConfig(1));
  std::vector<std::set<std::int64_t>> seen(6);
  for (std::size_t i = 0; i < out.labels.size(); ++i) {
    EXPECT_GE(out.labels.segment[i], 0);
    EXPECT_LT(out.labels.segment[i], 40);
    seen[out.labels.user[i]].insert(out.labels.segment[i]);
  }
  for (const auto& s : seen) EXPECT_EQ(s.size(), 15u);
  EXPECT_NE(seen[0], seen[1]);
  EXPECT_EQ(out.labels.user_ids.front(), "user0");
  spec.labels_per_user = 41;
  EXPECT_THROW(sampleUsers(spec, pool, handConfig(1)), Error);
}

TEST(UsersSampling, SameSeedGivesIdenticalFiles) {
  const data::Pool pool = testing::hopperPool(handSegments(30));
  SampleConfig spec = testing::paperSample();
  spec.users = 5;
  spec.labels_per_user = 12;
  spec.seed = 77;
  const std::string a = ::testing::TempDir() + "/users_same_a.h5";
  const std::string b = ::testing::TempDir() + "/users_same_b.h5";
  const std::string c = ::testing::TempDir() + "/users_same_c.h5";
  const auto first = sampleUsers(spec, pool, handConfig(2));
  data::saveLabels(a, first.labels, first.truth);
  const auto second = sampleUsers(spec, pool, handConfig(2));
  data::saveLabels(b, second.labels, second.truth);
  spec.seed = 78;
  const auto third = sampleUsers(spec, pool, handConfig(2));
  data::saveLabels(c, third.labels, third.truth);
  const data::LabelSet la = data::loadLabels(a), lb = data::loadLabels(b), lc = data::loadLabels(c);
  EXPECT_EQ(la.segment, lb.segment);
  EXPECT_EQ(la.value, lb.value);
  EXPECT_EQ(la.weight, lb.weight);
  EXPECT_EQ(la.user, lb.user);
  const data::GroundTruth ga = data::loadGroundTruth(a), gb = data::loadGroundTruth(b);
  EXPECT_EQ(ga.w, gb.w);
  EXPECT_EQ(ga.noise_type, gb.noise_type);
  EXPECT_EQ(ga.clean_value, gb.clean_value);
  EXPECT_NE(la.segment, lc.segment);  // another seed, other draws
  for (const auto& p : {a, b, c}) std::remove(p.c_str());
}

TEST(UsersPreferences, EveryDistIsOnTheSimplexAndSeeded) {
  const PreferencesConfig p =
      preferencesConfigFrom(testing::repoConfig("users.yaml").section("preferences"));
  for (const auto& dist : distNames()) {
    const Eigen::MatrixXd w = samplePreferences(dist, 300, 4, p);
    for (int i = 0; i < w.rows(); ++i) {
      EXPECT_GE(w.row(i).minCoeff(), 0.0) << dist;
      EXPECT_NEAR(w.row(i).sum(), 1.0, 1e-12) << dist;
    }
    EXPECT_EQ(w, samplePreferences(dist, 300, 4, p)) << dist;
    EXPECT_NE(w, samplePreferences(dist, 300, 5, p)) << dist;
  }
  EXPECT_THROW(samplePreferences("clusters", 3, 0, p), Error);
}

TEST(UsersPreferences, ShapesBehaveAsDocumented) {
  const PreferencesConfig p =
      preferencesConfigFrom(testing::repoConfig("users.yaml").section("preferences"));
  const int n = 600;
  // groups: users i mod G sit around their centre (Dirichlet mean is the centre).
  const Eigen::MatrixXd g3 = samplePreferences("three_groups", n, 1, p);
  for (int g = 0; g < 3; ++g) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = g; i < n; i += 3) mean += g3.row(i).transpose();
    mean /= n / 3;
    EXPECT_LT((mean - p.three_groups[g]).norm(), 0.02) << g;
  }
  // edge: one component is at most edge_width.
  const Eigen::MatrixXd e = samplePreferences("edge", n, 1, p);
  for (int i = 0; i < n; ++i) EXPECT_LE(e.row(i).minCoeff(), p.edge_width + 1e-12);
  // random: uniform on the simplex has mean 1/3 and per-component variance 1/18.
  const Eigen::MatrixXd r = samplePreferences("random", 6000, 1, p);
  for (int c = 0; c < 3; ++c) {
    double mean = 0, var = 0;
    for (int i = 0; i < r.rows(); ++i) mean += r(i, c) / r.rows();
    for (int i = 0; i < r.rows(); ++i) var += (r(i, c) - mean) * (r(i, c) - mean) / r.rows();
    EXPECT_NEAR(mean, 1.0 / 3, 4 * std::sqrt(1.0 / 18 / 6000));
    EXPECT_NEAR(var, 1.0 / 18, 0.005);
  }
}

}  // namespace
}  // namespace prec::users
