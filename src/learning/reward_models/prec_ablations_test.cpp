// PREC's ablations (Table 2): registered after PREC and built with their K, bad names named;
// PREC-noLeaky is PREC(K) with nu set to 0 by hand and PREC-noBoth PREC-noSPR with nu 0; and
// PREC-noSPR reads the raw (s, a) only: the SPR features do not change its rewards.
#include <gtest/gtest.h>

#include "learning/reward_models/prec_ablations.h"
#include "learning/reward_models/reward_models_test_support.h"
#include "learning/reward_models/user_subset.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec::learning {
namespace {

// The test-scale config with small heads (at a higher lr, so the short schedule learns) and a
// small SPR shape (the encoder PREC-noSPR trains takes it).
RewardModelConfig ablationConfig(const std::string& overrides = "{}") {
  RewardModelConfig c = testRewardModelConfig(overrides);
  c.clustering.reward_heads.hidden = {32, 32};
  c.clustering.reward_heads.lr = 1e-3;
  c.spr.hidden = {32, 32};
  c.spr.latent = 16;
  return c;
}

double meanTrainAccuracy(RewardModel& m, const SplitSet& s) {
  double sum = 0;
  for (int u = 0; u < s.train.num_users; ++u) sum += userLabelAccuracy(m, s.trainInputs(), u);
  return sum / s.train.num_users;
}

nn::Matrix rewardsOf(RewardModel& m, const SplitSet& s, int r) {
  return m.stepRewards(r, {s.train.features, s.states, s.actions});
}

// Same users' rewards and the same per-step rewards, bit for bit.
void expectSameModel(RewardModel& a, RewardModel& b, const SplitSet& s) {
  ASSERT_EQ(a.numRewards(), b.numRewards());
  ASSERT_EQ(a.numUsers(), b.numUsers());
  for (int u = 0; u < a.numUsers(); ++u) EXPECT_EQ(a.rewardOfUser(u), b.rewardOfUser(u)) << u;
  for (int r = 0; r < a.numRewards(); ++r) EXPECT_EQ(rewardsOf(a, s, r), rewardsOf(b, s, r)) << r;
}

TEST(PrecAblations, RegisteredAfterPrecAndBuiltWithTheirK) {
  const std::vector<std::string> names = rewardModelNames();
  const auto prec = std::find(names.begin(), names.end(), "PREC");
  ASSERT_NE(prec, names.end());
  EXPECT_EQ(std::vector<std::string>(prec + 1, prec + 4), precAblationNames());
  EXPECT_EQ(precAblationNames(),
            (std::vector<std::string>{"PREC-noSPR", "PREC-noLeaky", "PREC-noBoth"}));
  EXPECT_TRUE(isPrecAblation("PREC-noBoth"));
  EXPECT_FALSE(isPrecAblation("PREC"));
  EXPECT_FALSE(isPrecAblation("PREC-noSPR(3)"));
  const RewardModelConfig c = ablationConfig();
  EXPECT_EQ(makeRewardModel("PREC-noSPR(3)", c)->name(), "PREC-noSPR(3)");
  EXPECT_EQ(makeRewardModel("PREC-noLeaky(2)", c)->name(), "PREC-noLeaky(2)");
  EXPECT_EQ(makeRewardModel("PREC-noBoth(5)", c)->name(), "PREC-noBoth(5)");
  EXPECT_EQ(makeRewardModel("PREC-noSPR(3)", c)->input(), RewardInput::kStateAction);
  EXPECT_EQ(makeRewardModel("PREC-noBoth(3)", c)->input(), RewardInput::kStateAction);
  EXPECT_EQ(makeRewardModel("PREC-noLeaky(3)", c)->input(), RewardInput::kFeatures);
  for (const auto& [name, expected] : std::vector<std::pair<std::string, std::string>>{
           {"PREC-noSPR(x)", "reward model PREC-noSPR(K): K 'x' is not an integer >= 1"},
           {"PREC-noSPR", "reward model PREC-noSPR(K): K '' is not an integer >= 1"},
           {"PREC-noLeaky(0)", "reward model PREC-noLeaky(K): K '0' is not an integer >= 1"},
           {"PREC-noBoth(2.5)", "reward model PREC-noBoth(K): K '2.5' is not an integer >= 1"},
           {"PREC-noSpr(2)", "'PREC-noSpr(2)' is not one of: Pooled"}})
    EXPECT_NE(errorOf([&] { makeRewardModel(name, c); }).find(expected), std::string::npos)
        << name << ": " << errorOf([&] { makeRewardModel(name, c); });
}

TEST(PrecAblations, NoLeakyIsPrecWithNuSetToZeroByHand) {
  const SplitSet s = makeSplitSet(groupRecoverySpec(), 6);
  auto ablation = makeRewardModel("PREC-noLeaky(3)", ablationConfig());
  auto by_hand = makeRewardModel("PREC(3)", ablationConfig("{em: {nu: 0}}"));
  auto leaky = makeRewardModel("PREC(3)", ablationConfig());
  ASSERT_GT(ablationConfig().clustering.em.nu, 0);
  for (RewardModel* m : {ablation.get(), by_hand.get(), leaky.get()}) m->fit(s.trainInputs(), 5);
  expectSameModel(*ablation, *by_hand, s);
  // The leak matters on this data, so the equality above is not vacuous.
  bool differs = false;
  for (int r = 0; r < 3; ++r) differs |= rewardsOf(*ablation, s, r) != rewardsOf(*leaky, s, r);
  EXPECT_TRUE(differs);
}

TEST(PrecAblations, NoBothIsNoSprWithNuSetToZeroByHand) {
  const SplitSet s = makeSplitSet(groupRecoverySpec(), 6);
  auto both = makeRewardModel("PREC-noBoth(2)", ablationConfig());
  auto by_hand = makeRewardModel("PREC-noSPR(2)", ablationConfig("{em: {nu: 0}}"));
  auto no_spr = makeRewardModel("PREC-noSPR(2)", ablationConfig());
  for (RewardModel* m : {both.get(), by_hand.get(), no_spr.get()}) m->fit(s.trainInputs(), 5);
  expectSameModel(*both, *by_hand, s);
  bool differs = false;
  for (int r = 0; r < 2; ++r) differs |= rewardsOf(*both, s, r) != rewardsOf(*no_spr, s, r);
  EXPECT_TRUE(differs);
}

TEST(PrecAblations, NoSprReadsTheRawStateAndActionOnly) {
  const SplitSet s = makeSplitSet(groupRecoverySpec(), 6);
  auto model = makeRewardModel("PREC-noSPR(3)", ablationConfig());
  EXPECT_NE(errorOf([&] {
              model->fit({&s.train, nullptr, nullptr}, 0);
            }).find("PREC-noSPR(3): reads the raw state and action"),
            std::string::npos);
  model->fit(s.trainInputs(), 2);
  ASSERT_EQ(model->numRewards(), 3);
  // The same labels over other (here: zero) SPR features give the same rewards, which read
  // the raw input alone (no features given).
  SplitSet blank = s;
  blank.train.features.setZero();
  auto again = makeRewardModel("PREC-noSPR(3)", ablationConfig());
  again->fit(blank.trainInputs(), 2);
  const nn::Matrix none;
  for (int r = 0; r < 3; ++r)
    EXPECT_EQ(model->stepRewards(r, {none, s.states, s.actions}), rewardsOf(*again, s, r)) << r;
  for (int u = 0; u < s.train.num_users; ++u)
    EXPECT_EQ(model->rewardOfUser(u), again->rewardOfUser(u));
  // Seeded: another seed, another fit.
  again->fit(s.trainInputs(), 3);
  EXPECT_NE(rewardsOf(*model, s, 0), rewardsOf(*again, s, 0));
  EXPECT_NE(errorOf([&] {
              model->stepRewards(0, {none, s.actions, s.actions});
            }).find("PREC-noSPR(3): states 3x"),
            std::string::npos);
  // It learns the users' labels: against the same model left at its initialisation.
  auto untrained =
      makeRewardModel("PREC-noSPR(3)", ablationConfig("{em: {init_epochs: 0, iterations: 0}}"));
  untrained->fit(s.trainInputs(), 2);
  const double fitted = meanTrainAccuracy(*model, s), initial = meanTrainAccuracy(*untrained, s);
  EXPECT_GE(fitted, initial + 0.1) << fitted << " vs " << initial;
}

TEST(PrecAblations, ANewUserIsAssignedThroughTheLearnedEncoder) {
  const SplitSet s = makeSplitSet(groupRecoverySpec(), 6);
  for (const char* name : {"PREC-noSPR(3)", "PREC-noLeaky(3)"}) {
    auto model = makeRewardModel(name, ablationConfig());
    model->fit(s.trainInputs(), 2);
    ASSERT_TRUE(model->supportsNewUsers());
    // A newcomer with user u's labels goes where u went.
    for (int u : {0, 1, 2}) {
      const LabelledSegments own = userSubset(s.train, u);
      const nn::Matrix states = own.features.topRows(13), actions = own.features.bottomRows(3);
      const int row = model->addUser({&own, &states, &actions}, 0);
      EXPECT_EQ(model->rewardOfUser(row), model->rewardOfUser(u)) << name << " user " << u;
    }
    EXPECT_EQ(model->numRewards(), 3);
  }
}

}  // namespace
}  // namespace prec::learning
