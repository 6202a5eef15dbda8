// The reward-model interface, its registry and config, Pooled, Indiv and the PREC(K) adapter,
// on small synthetic sets with known groups.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "learning/leaky_em.h"
#include "learning/prec_fit.h"
#include "learning/reward_models/prec_reward_model.h"
#include "learning/reward_models/reward_models_test_support.h"
#include "learning/reward_models/user_subset.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec::learning {
namespace {

TEST(RewardModels, RegistryInThePapersOrder) {
  const std::vector<std::string> names = rewardModelNames();
  const std::vector<std::string> paper = {"Pooled",     "Indiv",        "RLDHP",
                                          "IdEmb",      "VPL",          "PREC",
                                          "PREC-noSPR", "PREC-noLeaky", "PREC-noBoth"};
  std::vector<std::string> expected;
  for (const auto& n : paper)
    if (std::find(names.begin(), names.end(), n) != names.end()) expected.push_back(n);
  EXPECT_EQ(names, expected);
  for (const char* n : {"Pooled", "Indiv", "PREC"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const RewardModelConfig c = testRewardModelConfig();
  EXPECT_NE(errorOf([&] { makeRewardModel("Oracle", c); }).find("'Oracle' is not one of: Pooled"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { makeRewardModel("Pooled(2)", c); }).find("takes no argument"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { makeRewardModel("PREC", c); }).find("K '' is not an integer"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { makeRewardModel("PREC(x)", c); }).find("K 'x'"), std::string::npos);
  EXPECT_NE(errorOf([&] { makeRewardModel("PREC(3", c); }).find("Name(argument)"),
            std::string::npos);
  EXPECT_EQ(makeRewardModel("PREC(3)", c)->name(), "PREC(3)");
}

TEST(RewardModels, ConfigErrorsNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{reward_models: {idemb_lr: -1}}", "reward_models.idemb_lr: -1 is not > 0"},
      {"{reward_models: {vpl_latent: 0}}", "reward_models.vpl_latent: 0 is not >= 1"},
      {"{reward_models: {rldhp_dropout: 1}}", "reward_models.rldhp_dropout: 1 is not in [0, 1)"},
      {"{reward_models: {indiv_epochs: 0}}", "reward_models.indiv_epochs: 0 is not >= 1"},
      {"{reward_models: {vpl_hidden: [8, 0]}}", "reward_models.vpl_hidden: has a width 0"},
      {"{reward_models: {rldhp_phi: -0.5}}", "reward_models.rldhp_phi: -0.5 is not >= 0"},
  };
  for (const auto& [yaml, expected] : cases)
    EXPECT_NE(errorOf([&] { testRewardModelConfig(yaml); }).find(expected), std::string::npos)
        << yaml << ": " << errorOf([&] { testRewardModelConfig(yaml); });
  // A typo beside the real keys, and a missing key.
  std::ifstream file(std::string(PREC_TEST_ROOT) + "/config/paper.yaml");
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string anchor = "reward_models:";
  const auto at = text.find('\n', text.find("\n" + anchor) + 1);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 1, "  pooled_epoch: 2\n");
  const Config typo = Config::parse(text, "typo");
  EXPECT_NE(errorOf([&] {
              rewardModelsConfigFrom(typo.section("reward_models"));
            }).find("unknown key reward_models.pooled_epoch "),
            std::string::npos);
  const Config missing = Config::parse("{pooled_epochs: 1}", "missing");
  EXPECT_NE(errorOf([&] { rewardModelsConfigFrom(missing.root()); }).find("indiv_epochs: missing"),
            std::string::npos);
}

TEST(RewardModels, InputsAreChecked) {
  const SplitSet s = makeSplitSet({}, 5);
  auto pooled = makeRewardModel("Pooled", testRewardModelConfig());
  EXPECT_NE(errorOf([&] { pooled->fit({}, 0); }).find("Pooled: no labelled data"),
            std::string::npos);
  const nn::Matrix none;
  EXPECT_NE(errorOf([&] {
              pooled->stepRewards(0, {s.train.features, none, none});
            }).find("Pooled: not fitted"),
            std::string::npos);
  pooled->fit(s.trainInputs(), 0);
  EXPECT_NE(errorOf([&] {
              pooled->stepRewards(1, {s.train.features, none, none});
            }).find("reward 1 is not in [0, 1)"),
            std::string::npos);
  const nn::Matrix wrong(3, 4);
  EXPECT_NE(errorOf([&] {
              pooled->stepRewards(0, {wrong, none, none});
            }).find("3 rows"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { pooled->rewardOfUser(12); }).find("user 12 is not in [0, 12)"),
            std::string::npos);
}

TEST(Pooled, OneRewardForEveryUserSeededAndItLearnsASharedPreference) {
  SyntheticSpec spec;
  spec.groups = 1;  // everyone agrees: one reward can serve them all
  const SplitSet s = makeSplitSet(spec, 10);
  auto a = makeRewardModel("Pooled", testRewardModelConfig());
  a->fit(s.trainInputs(), 3);
  EXPECT_EQ(a->numRewards(), 1);
  ASSERT_EQ(a->numUsers(), spec.users);
  for (int u = 0; u < spec.users; ++u) EXPECT_EQ(a->rewardOfUser(u), 0);
  const nn::Matrix none;
  const nn::Matrix r = a->stepRewards(0, {s.train.features, none, none});
  EXPECT_EQ(r.rows(), 1);
  EXPECT_EQ(r.cols(), s.train.features.cols());
  auto b = makeRewardModel("Pooled", testRewardModelConfig());
  b->fit(s.trainInputs(), 3);
  EXPECT_EQ(b->stepRewards(0, {s.train.features, none, none}), r);
  b->fit(s.trainInputs(), 4);
  EXPECT_NE(b->stepRewards(0, {s.train.features, none, none}), r);
  EXPECT_GE(meanHeldOutAccuracy(*a, s), 0.8);
  // A new user is served the one reward.
  ASSERT_TRUE(a->supportsNewUsers());
  const LabelledSegments own = userSubset(s.train, 0);
  EXPECT_EQ(a->addUser({&own, nullptr, nullptr}, 0), spec.users);
  EXPECT_EQ(a->rewardOfUser(spec.users), 0);
  EXPECT_EQ(a->numRewards(), 1);
}

TEST(Indiv, EachUserTrainsOnTheirOwnLabelsOnly) {
  const SplitSet s = makeSplitSet({}, 5);
  auto indiv =
      makeRewardModel("Indiv", testRewardModelConfig("{reward_models: {indiv_epochs: 20}}"));
  indiv->fit(s.trainInputs(), 0);
  ASSERT_EQ(indiv->numRewards(), 12);
  for (int u = 0; u < 12; ++u) EXPECT_EQ(indiv->rewardOfUser(u), u);
  const nn::Matrix none;
  const nn::Matrix r3 = indiv->stepRewards(3, {s.train.features, none, none});
  // Flipping every label of user 5 leaves user 3's reward exactly as it was.
  SplitSet flipped = s;
  for (int m = 0; m < flipped.train.numLabels(); ++m)
    if (flipped.train.user[m] == 5) flipped.train.value[m] = 1.0f - flipped.train.value[m];
  auto other =
      makeRewardModel("Indiv", testRewardModelConfig("{reward_models: {indiv_epochs: 20}}"));
  other->fit(flipped.trainInputs(), 0);
  EXPECT_EQ(other->stepRewards(3, {s.train.features, none, none}), r3);
  EXPECT_NE(other->stepRewards(5, {s.train.features, none, none}),
            indiv->stepRewards(5, {s.train.features, none, none}));
  // A new user gets a reward of their own.
  const LabelledSegments own = userSubset(s.train, 2);
  const int row = indiv->addUser({&own, nullptr, nullptr}, 9);
  EXPECT_EQ(row, 12);
  EXPECT_EQ(indiv->rewardOfUser(row), 12);
  EXPECT_EQ(indiv->numRewards(), 13);
}

TEST(PrecAdapter, ServesTheHeadsAndTheAssignmentOfPrec) {
  const SplitSet s = makeSplitSet({}, 5);
  const RewardModelConfig c = testRewardModelConfig();
  PrecFit fit = fitPrec(s.train, 2, 0, c.clustering.reward_heads, c.clustering.em,
                        *makeClusteringMethod(c.clustering.em.init, c.clustering));
  RewardHeads heads = fit.heads;
  auto adapter = precRewardModel(fit.heads, fit.em.z);
  EXPECT_EQ(adapter->name(), "PREC(2)");
  EXPECT_EQ(adapter->numRewards(), 2);
  for (int u = 0; u < 12; ++u) EXPECT_EQ(adapter->rewardOfUser(u), fit.em.z[u]);
  const nn::Matrix none;
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(adapter->stepRewards(k, {s.train.features, none, none}),
              heads.stepRewards(k, s.train.features));
  // A new user goes where PREC's own E-step puts them.
  const LabelledSegments own = userSubset(s.train, 7);
  const int row = adapter->addUser({&own, nullptr, nullptr}, 0);
  EXPECT_EQ(adapter->rewardOfUser(row), assignNewUser(heads, own).cluster);
  // Built by name, it fits PREC itself: the same assignment for the same seed.
  auto named = makeRewardModel("PREC(2)", c);
  named->fit(s.trainInputs(), 0);
  for (int u = 0; u < 12; ++u) EXPECT_EQ(named->rewardOfUser(u), fit.em.z[u]);
  EXPECT_NE(errorOf([&] {
              precRewardModel(heads, std::vector<int>(12, 2));
            }).find("user 0's cluster 2 is not in [0, 2)"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              makeRewardModel("PREC(13)", c)->fit(s.trainInputs(), 0);
            }).find("K 13 is more than the 12 users"),
            std::string::npos);
}

TEST(IdEmb, ReadsTheRawInputAndANewUserGetsAnEmbeddingOfTheirOwn) {
  SyntheticSpec spec;
  spec.users = 8;
  spec.labels_per_user = 80;
  const SplitSet s = makeSplitSet(spec, 20);
  auto idemb = makeRewardModel("IdEmb", testRewardModelConfig());
  EXPECT_EQ(idemb->input(), RewardInput::kStateAction);
  EXPECT_NE(errorOf([&] {
              idemb->fit({&s.train, nullptr, nullptr}, 0);
            }).find("IdEmb: reads the raw state and action"),
            std::string::npos);
  idemb->fit(s.trainInputs(), 0);
  ASSERT_EQ(idemb->numRewards(), 8);
  for (int u = 0; u < 8; ++u) EXPECT_EQ(idemb->rewardOfUser(u), u);
  const nn::Matrix none;
  EXPECT_NE(errorOf([&] {
              idemb->stepRewards(0, {s.train.features, none, none});
            }).find("do not fit obs_dim 13, act_dim 3"),
            std::string::npos);
  // A newcomer who labels like user 0 (group 0): the network frozen, their fitted embedding
  // predicts user 0's held-out labels better than user 1's (group 1).
  const LabelledSegments own = userSubset(s.train, 0);
  const nn::Matrix states = own.features.topRows(13), actions = own.features.bottomRows(3);
  const int row = idemb->addUser({&own, &states, &actions}, 5);
  EXPECT_EQ(row, 8);
  EXPECT_EQ(idemb->rewardOfUser(row), 8);
  SplitSet as_new = s;
  for (auto& u : as_new.heldout.user) u = u == 0 ? 8 : (u == 1 ? 9 : u);
  as_new.heldout.num_users = 10;
  const LabelledSegments other = userSubset(s.train, 1);
  const nn::Matrix s1 = other.features.topRows(13), a1 = other.features.bottomRows(3);
  idemb->addUser({&other, &s1, &a1}, 5);
  // Rows 8 and 9 now hold users 0 and 1's held-out labels, served by the newcomers' rewards.
  const double same = userLabelAccuracy(*idemb, as_new.heldoutInputs(), 8);
  const double cross = [&] {
    SplitSet swapped = as_new;
    for (auto& u : swapped.heldout.user) u = u == 8 ? 9 : (u == 9 ? 8 : u);
    return userLabelAccuracy(*idemb, swapped.heldoutInputs(), 8);
  }();
  EXPECT_GT(same, cross + 0.1) << same << " vs " << cross;
}

TEST(Vpl, ServesEachUserTheRewardOfTheirCachedPosteriorMean) {
  const SplitSet s = makeSplitSet({}, 5);
  auto vpl = makeRewardModel("VPL", testRewardModelConfig("{reward_models: {vpl_epochs: 5}}"));
  vpl->fit(s.trainInputs(), 0);
  ASSERT_EQ(vpl->numRewards(), 12);
  const nn::Matrix none;
  // A newcomer with exactly user 4's labels is encoded to user 4's context: the same reward.
  const LabelledSegments own = userSubset(s.train, 4);
  const int row = vpl->addUser({&own, nullptr, nullptr}, 0);
  EXPECT_EQ(vpl->rewardOfUser(row), 12);
  const nn::Matrix r4 = vpl->stepRewards(4, {s.train.features, none, none});
  EXPECT_TRUE(vpl->stepRewards(12, {s.train.features, none, none}).isApprox(r4, 1e-5f));
  EXPECT_FALSE(vpl->stepRewards(5, {s.train.features, none, none}).isApprox(r4, 1e-3f));
  auto again = makeRewardModel("VPL", testRewardModelConfig("{reward_models: {vpl_epochs: 5}}"));
  again->fit(s.trainInputs(), 0);
  EXPECT_EQ(again->stepRewards(4, {s.train.features, none, none}), r4);
}

TEST(Rldhp, OneConfidenceWeightedRewardThatLearnsASharedPreference) {
  SyntheticSpec spec;
  spec.groups = 1;
  const SplitSet s = makeSplitSet(spec, 10);
  auto rldhp = makeRewardModel("RLDHP", testRewardModelConfig());
  rldhp->fit(s.trainInputs(), 0);
  EXPECT_EQ(rldhp->numRewards(), 1);
  for (int u = 0; u < spec.users; ++u) EXPECT_EQ(rldhp->rewardOfUser(u), 0);
  const double acc = meanHeldOutAccuracy(*rldhp, s);
  std::cout << "RLDHP held-out accuracy (one group) " << acc << "\n";
  EXPECT_GE(acc, 0.75);
  const nn::Matrix none;
  auto again = makeRewardModel("RLDHP", testRewardModelConfig());
  again->fit(s.trainInputs(), 0);
  EXPECT_EQ(again->stepRewards(0, {s.train.features, none, none}),
            rldhp->stepRewards(0, {s.train.features, none, none}));
}

// Every per-user method recovers its users' preferences better than one pooled reward: two
// groups with opposed axes, held-out labels of each user scored under that user's reward.
class BeatsPooled : public ::testing::TestWithParam<const char*> {};

TEST_P(BeatsPooled, HeldOutLabelAccuracyPerUser) {
  SyntheticSpec spec;
  spec.users = 8;
  spec.labels_per_user = 100;
  spec.groups = 2;
  const SplitSet s = makeSplitSet(spec, 30);
  const RewardModelConfig c = testRewardModelConfig();
  auto pooled = makeRewardModel("Pooled", c);
  pooled->fit(s.trainInputs(), 0);
  const double pooled_acc = meanHeldOutAccuracy(*pooled, s);
  auto method = makeRewardModel(GetParam(), c);
  method->fit(s.trainInputs(), 0);
  const double acc = meanHeldOutAccuracy(*method, s);
  RecordProperty("pooled_accuracy", std::to_string(pooled_acc));
  RecordProperty("accuracy", std::to_string(acc));
  EXPECT_GT(acc, pooled_acc + 0.05) << GetParam() << ": " << acc << " vs Pooled " << pooled_acc;
  std::cout << GetParam() << ": held-out accuracy " << acc << ", Pooled " << pooled_acc << "\n";
}

INSTANTIATE_TEST_SUITE_P(PerUserMethods, BeatsPooled, ::testing::Values("Indiv", "IdEmb", "VPL"));

}  // namespace
}  // namespace prec::learning
