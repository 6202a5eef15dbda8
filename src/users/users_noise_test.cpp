// Each noise type against its formula: realised change rates on synthetic scores must match
// the analytic expectation within 4 binomial standard deviations (the tolerance is derived,
// not tuned: sd = sqrt(sum_i p_i (1 - p_i)) / n for independent labels).
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "users/labeler.h"
#include "users/noise.h"
#include "users/noise_rates.h"
#include "users/scripted_users.h"
#include "util/error.h"

namespace prec::users {
namespace {

using data::NoiseType;
constexpr double kEta = 0.5;
constexpr int kN = 20000;

struct Synthetic {
  std::vector<double> s, s_myopic;
};

Synthetic synthetic(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> shift(0.0, 0.08);
  Synthetic x;
  for (int i = 0; i < kN; ++i) {
    x.s.push_back(unit(rng));
    x.s_myopic.push_back(std::clamp(x.s.back() + shift(rng), 0.0, 1.0));
  }
  return x;
}

NoiseConfig paperNoise() {
  return noiseConfigFrom(
      Config::load(std::string(PREC_TEST_ROOT) + "/config/paper.yaml").section("noise"));
}
NoiseLevel level1() { return noiseLevel(paperNoise(), 1); }
NoiseLevel level2() { return noiseLevel(paperNoise(), 2); }

// Runs one type over the synthetic labels; returns realised change share and compares it to
// the analytic per-label change probability p(s, s_myopic).
void checkType(NoiseType type, const NoiseLevel& lvl,
               const std::function<double(double, double)>& p_change) {
  const Synthetic x = synthetic(11);
  std::mt19937_64 rng(5);
  double expected = 0, var = 0;
  int changes = 0;
  for (int i = 0; i < kN; ++i) {
    const float clean = cleanLabel(x.s[i], kEta);
    const NoisyLabel y = applyNoise(type, x.s[i], x.s_myopic[i], kEta, lvl, rng);
    EXPECT_EQ(y.type, type);
    changes += changed(y, clean);
    const double p = p_change(x.s[i], x.s_myopic[i]);
    expected += p;
    var += p * (1 - p);
  }
  const double tol = 4.0 * std::sqrt(var) / kN + 1e-12;
  EXPECT_NEAR(double(changes) / kN, expected / kN, tol) << data::noiseTypeName(type);
}

double sigmoid(double z) {
  return 1.0 / (1.0 + std::exp(-z));
}

TEST(UsersNoise, PaperLevelsLoad) {
  const NoiseLevel a = level1(), b = level2();
  EXPECT_EQ(a.beta, 1.0);
  EXPECT_EQ(a.myopic, 0.90);
  EXPECT_EQ(a.mistake, 0.10);
  EXPECT_EQ(a.skip, 0.10);
  EXPECT_EQ(a.equal, 0.10);
  EXPECT_EQ(b.beta, 0.5);
  EXPECT_EQ(b.myopic, 0.85);
  EXPECT_EQ(b.mistake, 0.20);
  EXPECT_EQ(b.skip, 0.25);
  EXPECT_EQ(b.equal, 0.20);
  EXPECT_THROW(noiseLevel(paperNoise(), 3), Error);
  // Every key of a level is required, named with the file when missing.
  try {
    noiseConfigFrom(Config::parse("noise: {level1: {beta: 1}, level2: {}}", "inline")
                        .section("noise"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "config inline: noise.level1.myopic: missing");
  }
}

TEST(UsersNoise, StochasticFollowsSigmoid) {
  for (const NoiseLevel& lvl : {level1(), level2()})
    checkType(NoiseType::kStochastic, lvl, [&](double s, double) {
      const double p1 = sigmoid(lvl.beta * (s - kEta));
      return s > kEta ? 1 - p1 : p1;
    });
}

TEST(UsersNoise, StochasticIsNearlyDeterministicForLargeBeta) {
  NoiseLevel sharp = level1();
  sharp.beta = 1e4;
  checkType(NoiseType::kStochastic, sharp, [&](double s, double) {
    const double p1 = sigmoid(sharp.beta * (s - kEta));
    return s > kEta ? 1 - p1 : p1;
  });
}

TEST(UsersNoise, MyopicThresholdsTheMyopicScore) {
  checkType(NoiseType::kMyopic, level1(),
            [](double s, double m) { return (s > kEta) != (m > kEta) ? 1.0 : 0.0; });
}

TEST(UsersNoise, MistakeFlipsWithEps) {
  for (const NoiseLevel& lvl : {level1(), level2()})
    checkType(NoiseType::kMistake, lvl, [&](double, double) { return lvl.mistake; });
}

TEST(UsersNoise, SkipZeroesWeightKeepsValue) {
  const NoiseLevel lvl = level2();
  checkType(NoiseType::kSkip, lvl, [&](double, double) { return lvl.skip; });
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const NoisyLabel y = applyNoise(NoiseType::kSkip, 0.7, 0.7, kEta, lvl, rng);
    EXPECT_EQ(y.value, 1.0f);  // the value stays clean; only the weight drops
  }
}

TEST(UsersNoise, EqualGivesHalfInsideDelta) {
  const NoiseLevel lvl = level1();
  checkType(NoiseType::kEqual, lvl,
            [&](double s, double) { return std::abs(s - kEta) < lvl.equal ? 1.0 : 0.0; });
  std::mt19937_64 rng(1);
  EXPECT_EQ(applyNoise(NoiseType::kEqual, 0.55, 0, kEta, lvl, rng).value, 0.5f);
  EXPECT_EQ(applyNoise(NoiseType::kEqual, 0.65, 0, kEta, lvl, rng).value, 1.0f);
  EXPECT_EQ(applyNoise(NoiseType::kEqual, 0.35, 0, kEta, lvl, rng).value, 0.0f);
}

TEST(UsersNoise, TypesAreDrawnUniformly) {
  std::mt19937_64 rng(9);
  std::array<int, 6> counts{};
  const NoiseLevel lvl = level1();
  for (int i = 0; i < kN; ++i) ++counts[static_cast<int>(drawNoiseType(lvl, rng))];
  EXPECT_EQ(counts[0], 0);
  const double sd = std::sqrt(kN * 0.2 * 0.8);
  for (int t = 1; t <= 5; ++t) EXPECT_NEAR(counts[t], kN / 5.0, 4 * sd) << t;
  EXPECT_EQ(drawNoiseType(NoiseLevel{}, rng), NoiseType::kNone);
}

// The mixture: the expected share changed is the mean over the five types' probabilities.
TEST(UsersNoise, MixedLevelChangeRateMatchesAnalytic) {
  for (const NoiseLevel& lvl : {level1(), level2()}) {
    const Synthetic x = synthetic(21);
    std::mt19937_64 rng(17);
    double expected = 0, var = 0;
    int changes = 0;
    for (int i = 0; i < kN; ++i) {
      const double s = x.s[i], m = x.s_myopic[i];
      const NoiseType t = drawNoiseType(lvl, rng);
      changes += changed(applyNoise(t, s, m, kEta, lvl, rng), cleanLabel(s, kEta));
      const double p1 = sigmoid(lvl.beta * (s - kEta));
      const double p = (((s > kEta) ? 1 - p1 : p1) + ((s > kEta) != (m > kEta)) + lvl.mistake +
                        lvl.skip + (std::abs(s - kEta) < lvl.equal)) /
                       5.0;
      expected += p;
      var += p * (1 - p);
    }
    EXPECT_NEAR(double(changes) / kN, expected / kN, 4.0 * std::sqrt(var) / kN) << lvl.level;
  }
}

TEST(UsersNoise, NoneKeepsTheCleanLabel) {
  std::mt19937_64 rng(1);
  EXPECT_EQ(applyNoise(NoiseType::kNone, 0.51, 0.0, kEta, level2(), rng).value, 1.0f);
  EXPECT_EQ(applyNoise(NoiseType::kNone, 0.5, 1.0, kEta, level2(), rng).value, 0.0f);
}

TEST(UsersNoise, CountChangesCountsValueAndSkip) {
  data::LabelSet l;
  l.user_ids = {"a"};
  l.user = {0, 0, 0, 0};
  l.segment = {0, 1, 2, 3};
  l.value = {1.0f, 0.5f, 0.0f, 1.0f};
  l.weight = {1.0f, 1.0f, 0.0f, 1.0f};
  data::GroundTruth g;
  g.w = Eigen::MatrixXd::Constant(1, 3, 1.0 / 3);
  g.clean_value = {1.0f, 1.0f, 0.0f, 0.0f};
  g.noise_type = {NoiseType::kMyopic, NoiseType::kEqual, NoiseType::kSkip, NoiseType::kMistake};
  const ChangeCounts c = countChanges(l, g);
  EXPECT_EQ(c.labels, 4);
  EXPECT_EQ(c.changed, 3);  // equal (value), skip (weight), mistake (value)
  EXPECT_EQ(c.value_changed, 2);
  EXPECT_EQ(c.skipped, 1);
  EXPECT_EQ(c.changed_by_type[static_cast<int>(NoiseType::kMyopic)], 0);
  EXPECT_EQ(c.changed_by_type[static_cast<int>(NoiseType::kSkip)], 1);
  EXPECT_DOUBLE_EQ(c.share(), 0.75);
}

}  // namespace
}  // namespace prec::users
