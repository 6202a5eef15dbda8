// Held-out split (per-user share, rounding, determinism, independence between users) and the
// held-out accuracy of a cluster head (which labels count, the sign convention).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "learning/heldout.h"
#include "learning/synthetic_labels_test_support.h"
#include "util/error.h"

namespace prec::learning {
namespace {

// Users with the given label counts; label m points at segment 1000 * user + m so every label
// is recognisable after the split.
data::LabelSet labelsOf(const std::vector<int>& counts) {
  data::LabelSet s;
  s.meta.env = "hopper";
  for (std::size_t i = 0; i < counts.size(); ++i) {
    s.user_ids.push_back("u" + std::to_string(i));
    for (int m = 0; m < counts[i]; ++m) {
      s.user.push_back(static_cast<int>(i));
      s.segment.push_back(1000 * static_cast<std::int64_t>(i) + m);
      s.value.push_back(m % 3 == 0 ? 0.5f : float(m % 2));
      s.weight.push_back(m % 5 == 4 ? 0.0f : 1.0f);
    }
  }
  return s;
}

std::set<std::int64_t> heldSegmentsOf(const data::LabelSet& s, int user) {
  std::set<std::int64_t> out;
  for (std::size_t m = 0; m < s.size(); ++m)
    if (s.user[m] == user) out.insert(s.segment[m]);
  return out;
}

TEST(HeldOut, CountRoundsPerUserAndKeepsOneForTraining) {
  EXPECT_EQ(heldOutCount(50, 0.2), 10);
  EXPECT_EQ(heldOutCount(100, 0.2), 20);
  EXPECT_EQ(heldOutCount(7, 0.2), 1);  // 1.4
  EXPECT_EQ(heldOutCount(8, 0.2), 2);  // 1.6
  EXPECT_EQ(heldOutCount(5, 0.1), 1);  // 0.5 rounds up
  EXPECT_EQ(heldOutCount(2, 0.9), 1);  // 1.8 -> 2, capped at n - 1
  EXPECT_EQ(heldOutCount(1, 0.5), 0);
  EXPECT_EQ(heldOutCount(0, 0.5), 0);
  EXPECT_EQ(heldOutCount(50, 0.0), 0);
}

TEST(HeldOut, SplitHoldsAShareOfEachUserAndLosesNothing) {
  const data::LabelSet all = labelsOf({50, 7, 1, 0});
  const HeldOutSplit split = splitHeldOut(all, 0.2, 11);
  EXPECT_EQ(split.train.user_ids, all.user_ids);
  EXPECT_EQ(split.heldout.user_ids, all.user_ids);
  EXPECT_EQ(split.heldout.meta.env, "hopper");
  EXPECT_EQ(heldSegmentsOf(split.heldout, 0).size(), 10u);
  EXPECT_EQ(heldSegmentsOf(split.heldout, 1).size(), 1u);
  EXPECT_EQ(heldSegmentsOf(split.heldout, 2).size(), 0u);
  EXPECT_EQ(split.train.size() + split.heldout.size(), all.size());
  // Every label lands in exactly one half, with its value and weight, in input order.
  std::set<std::int64_t> seen;
  for (const data::LabelSet* half : {&split.train, &split.heldout}) {
    EXPECT_TRUE(std::is_sorted(half->segment.begin(), half->segment.end()));
    for (std::size_t m = 0; m < half->size(); ++m) {
      EXPECT_TRUE(seen.insert(half->segment[m]).second);
      const std::int64_t i = half->segment[m] / 1000, j = half->segment[m] % 1000;
      EXPECT_EQ(half->user[m], i);
      EXPECT_EQ(half->value[m], all.value[std::size_t(i == 0 ? j : 50 + j)]);
      EXPECT_EQ(half->weight[m], all.weight[std::size_t(i == 0 ? j : 50 + j)]);
    }
  }
  EXPECT_EQ(seen.size(), all.size());
}

TEST(HeldOut, SplitIsSeededAndUsersAreIndependent) {
  const data::LabelSet all = labelsOf({50, 30});
  const HeldOutSplit a = splitHeldOut(all, 0.2, 5), b = splitHeldOut(all, 0.2, 5);
  EXPECT_EQ(a.heldout.segment, b.heldout.segment);
  const HeldOutSplit c = splitHeldOut(all, 0.2, 6);
  EXPECT_NE(heldSegmentsOf(a.heldout, 0), heldSegmentsOf(c.heldout, 0));
  // User 0's held-out labels do not move when user 1 gives more labels.
  const HeldOutSplit d = splitHeldOut(labelsOf({50, 45}), 0.2, 5);
  EXPECT_EQ(heldSegmentsOf(a.heldout, 0), heldSegmentsOf(d.heldout, 0));
}

TEST(HeldOut, ShareOutsideTheRangeNamesTheKey) {
  const data::LabelSet all = labelsOf({10});
  for (double bad : {1.0, -0.1, 2.0}) {
    try {
      splitHeldOut(all, bad, 0);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("heldout_share"), std::string::npos) << e.what();
    }
  }
}

// A tiny LabelledSegments: S segments of T steps with random features, no labels yet.
LabelledSegments segmentsOnly(int users, int segments, int t, int dim, std::uint64_t seed) {
  LabelledSegments d;
  d.num_users = users;
  d.segment_length = t;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  d.features.resize(dim, segments * t);
  for (Eigen::Index i = 0; i < d.features.size(); ++i) d.features.data()[i] = normal(rng);
  return d;
}

void addLabel(LabelledSegments& d, int user, int segment, float value, float weight = 1.0f) {
  d.user.push_back(user);
  d.segment.push_back(segment);
  d.value.push_back(value);
  d.weight.push_back(weight);
}

RewardHeadConfig tinyHeads() {
  RewardHeadConfig c;
  c.ensemble = 3;
  c.hidden = {8};
  c.dropout = 0.1;
  c.lr = 1e-3;
  c.weight_decay = 0;
  c.batch = 4;
  return c;
}

TEST(HeldOutAccuracy, CountsOnlyDecidedLabelsOfTheClustersUsers) {
  LabelledSegments d = segmentsOnly(3, 6, 5, 4, 3);
  RewardHeads heads(tinyHeads(), 4, 2, 9);
  addLabel(d, 0, 0, 0.0f);  // placeholder so segmentScores sees the data; replaced below
  const Eigen::MatrixXd scores = heads.segmentScores(d);
  const Eigen::VectorXd mean1 = scores.middleRows(3, 3).colwise().mean();  // cluster 1
  const auto agree = [&](int s) { return mean1[s] > 0 ? 1.0f : 0.0f; };
  const auto disagree = [&](int s) { return 1.0f - agree(s); };
  d.user.clear(), d.segment.clear(), d.value.clear(), d.weight.clear();
  addLabel(d, 0, 0, agree(0));
  addLabel(d, 0, 1, agree(1));
  addLabel(d, 0, 2, disagree(2));
  addLabel(d, 0, 3, 0.5f);         // equal: not counted
  addLabel(d, 0, 4, agree(4), 0);  // skipped: not counted
  addLabel(d, 2, 5, agree(5));
  for (int s = 0; s < 3; ++s) addLabel(d, 1, s, disagree(s));  // user 1 is not in cluster 1
  const HeldOutAccuracy a = heldOutAccuracy(heads, 1, d, {0, 2});
  EXPECT_EQ(a.counted, 4);
  EXPECT_EQ(a.correct, 3);
  EXPECT_DOUBLE_EQ(a.accuracy, 0.75);
  // Only user 1: all three wrong.
  const HeldOutAccuracy b = heldOutAccuracy(heads, 1, d, {1});
  EXPECT_EQ(b.counted, 3);
  EXPECT_EQ(b.correct, 0);
  // No user: nothing counted.
  const HeldOutAccuracy none = heldOutAccuracy(heads, 1, d, {});
  EXPECT_EQ(none.counted, 0);
  EXPECT_EQ(none.accuracy, 0.0);
}

TEST(HeldOutAccuracy, ScoresTheRequestedClustersEnsemble) {
  // Labels that agree with cluster 1 everywhere score 1 there, and under cluster 0 exactly
  // the share of segments where the two clusters' signs agree.
  LabelledSegments d = segmentsOnly(1, 40, 5, 4, 4);
  RewardHeads heads(tinyHeads(), 4, 2, 21);
  addLabel(d, 0, 0, 0.0f);
  const Eigen::MatrixXd scores = heads.segmentScores(d);
  const Eigen::VectorXd mean0 = scores.middleRows(0, 3).colwise().mean();
  const Eigen::VectorXd mean1 = scores.middleRows(3, 3).colwise().mean();
  d.user.clear(), d.segment.clear(), d.value.clear(), d.weight.clear();
  int same_sign = 0;
  for (int s = 0; s < 40; ++s) {
    addLabel(d, 0, s, mean1[s] > 0 ? 1.0f : 0.0f);
    same_sign += (mean0[s] > 0) == (mean1[s] > 0);
  }
  ASSERT_LT(same_sign, 40) << "the two random heads should disagree somewhere";
  EXPECT_DOUBLE_EQ(heldOutAccuracy(heads, 1, d, {0}).accuracy, 1.0);
  EXPECT_DOUBLE_EQ(heldOutAccuracy(heads, 0, d, {0}).accuracy, same_sign / 40.0);
}

TEST(HeldOutAccuracy, OutOfRangeNamesTheClusterOrUser) {
  LabelledSegments d = segmentsOnly(2, 2, 5, 4, 1);
  addLabel(d, 0, 0, 1.0f);
  RewardHeads heads(tinyHeads(), 4, 2, 1);
  EXPECT_THROW(heldOutAccuracy(heads, 2, d, {0}), Error);
  try {
    heldOutAccuracy(heads, 0, d, {5});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("user 5"), std::string::npos) << e.what();
  }
}

// Every fifth label of each user held out, the rest for training; both keep the features.
std::pair<LabelledSegments, LabelledSegments> everyFifthHeldOut(const LabelledSegments& all) {
  LabelledSegments train = all, held = all;
  for (LabelledSegments* d : {&train, &held}) {
    d->user.clear(), d->segment.clear(), d->value.clear(), d->weight.clear();
  }
  for (int m = 0; m < all.numLabels(); ++m)
    addLabel(m % 5 == 4 ? held : train, all.user[m], all.segment[m], all.value[m], all.weight[m]);
  return {train, held};
}

TEST(PartitionHeldOutAccuracy, TheTrueGroupsPredictHeldOutLabelsBetterThanMixedOnes) {
  SyntheticSpec spec;  // 12 users in two groups (user i in group i % 2) that label differently
  spec.labels_per_user = 60;
  const SyntheticSet set = makeSyntheticSet(spec);
  const auto [train, held] = everyFifthHeldOut(set.data);
  RewardHeadConfig heads = tinyHeads();
  heads.batch = 32;
  std::vector<int> mixed(spec.users);  // each cluster holds half of each group
  for (int u = 0; u < spec.users; ++u) mixed[u] = (u / 2) % 2;
  const HeldOutAccuracy truth = partitionHeldOutAccuracy(train, held, set.group, 2, heads, 30, 5);
  const HeldOutAccuracy wrong = partitionHeldOutAccuracy(train, held, mixed, 2, heads, 30, 5);
  EXPECT_EQ(truth.counted, spec.users * spec.labels_per_user / 5);  // every held-out label
  EXPECT_EQ(wrong.counted, truth.counted);
  EXPECT_GT(truth.accuracy, 0.8);
  EXPECT_GT(truth.accuracy, wrong.accuracy + 0.1);
  // Seeded: the same call gives the same heads.
  EXPECT_EQ(partitionHeldOutAccuracy(train, held, set.group, 2, heads, 30, 5).correct,
            truth.correct);
}

TEST(PartitionHeldOutAccuracy, BadPartitionNamesTheUser) {
  const SyntheticSet set = makeSyntheticSet(SyntheticSpec{});
  const auto [train, held] = everyFifthHeldOut(set.data);
  std::vector<int> z(set.data.num_users, 0);
  z[3] = 2;
  try {
    partitionHeldOutAccuracy(train, held, z, 2, tinyHeads(), 1, 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("user 3 is in cluster 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(partitionHeldOutAccuracy(train, held, {0, 1}, 2, tinyHeads(), 1, 0), Error);
}

}  // namespace
}  // namespace prec::learning
