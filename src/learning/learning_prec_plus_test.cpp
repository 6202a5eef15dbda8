// PREC+ (prec_plus.h): registered, deterministic per seed, at least as good as PREC on
// synthetic known groups, restarts chosen by the final leaky ELBO, the features value picks the
// input, config errors name the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "learning/baselines/clustering_method.h"
#include "learning/learning_test_config.h"
#include "learning/prec_plus.h"
#include "learning/synthetic_labels_test_support.h"
#include "util/error.h"

namespace prec::learning {
namespace {

// Small heads and schedule (the same for PREC and PREC+), so each fit takes well under a second.
const char* kSmallSchedule =
    "{reward_heads: {ensemble: 2, hidden: [32, 32], batch: 64}, em: {init_epochs: 4, iterations: "
    "3}, prec_plus: {batch: 64}}";

SyntheticSet threeGroups() {
  SyntheticSpec spec;
  spec.users = 12;
  spec.groups = 3;
  spec.labels_per_user = 30;
  spec.segments = 150;
  spec.seed = 4;
  return makeSyntheticSet(spec);
}

std::string errorOf(const std::string& overrides) {
  try {
    precPlusConfigFrom(paperConfig(overrides).section("prec_plus"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PrecPlus, RegisteredAfterPrec) {
  const std::vector<std::string> names = clusteringMethodNames();
  const auto plus = std::find(names.begin(), names.end(), "PREC+");
  ASSERT_NE(plus, names.end());
  EXPECT_GT(plus - names.begin(), std::find(names.begin(), names.end(), "PREC") - names.begin());
  EXPECT_EQ(makeClusteringMethod("PREC+", clusteringConfigFrom(paperConfig()))->name(), "PREC+");
}

TEST(PrecPlus, LinearFitRecoversSyntheticGroups) {
  const SyntheticSet s = threeGroups();
  const Eigen::MatrixXd w = linearFitWeights(s.data, 1.0);
  EXPECT_EQ(w.rows(), 12);
  EXPECT_EQ(w.cols(), s.data.featureDim());
  EXPECT_GE(randIndex(linearFitAssignment(s.data, 3, 1.0, 0, 10), s.group), 0.9);
  // A user without labels has nothing to fit: its weights stay 0.
  LabelledSegments one_silent = s.data;
  one_silent.num_users = 13;
  EXPECT_TRUE(linearFitWeights(one_silent, 1.0).row(12).isZero());
}

TEST(PrecPlus, DeterministicPerSeedAndAtLeastAsGoodAsPrec) {
  const SyntheticSet s = threeGroups();
  const ClusteringInputs in{&s.data, nullptr};
  const ClusteringConfig cfg = clusteringConfigFrom(paperConfig(kSmallSchedule));
  auto plus = makeClusteringMethod("PREC+", cfg);
  const std::vector<int> z = plus->cluster(in, 3, 1);
  const std::string diagnostics = plus->diagnosticsJson();
  auto again = makeClusteringMethod("PREC+", cfg);
  EXPECT_EQ(again->cluster(in, 3, 1), z);
  EXPECT_EQ(again->diagnosticsJson(), diagnostics);
  // Another seed draws other heads and minibatches: the fit (its ELBO log) differs.
  again->cluster(in, 3, 2);
  EXPECT_NE(again->diagnosticsJson(), diagnostics);

  const std::vector<int> z_prec = makeClusteringMethod("PREC", cfg)->cluster(in, 3, 1);
  const double ri_plus = randIndex(z, s.group), ri_prec = randIndex(z_prec, s.group);
  EXPECT_GE(ri_plus, 0.9);
  std::printf("rand index PREC+ %.3f PREC %.3f\n", ri_plus, ri_prec);
  EXPECT_GE(ri_plus, ri_prec) << "PREC " << ri_prec;
  // The scorer reads final_log_lik: PREC+'s z is the final E-step's, like PREC's.
  const auto j = nlohmann::json::parse(diagnostics);
  EXPECT_EQ(j.at("final_log_lik").size(), 12u);
  EXPECT_EQ(j.at("initial_z").get<std::vector<int>>().size(), 12u);
}

TEST(PrecPlus, RestartsKeepTheHighestFinalElbo) {
  const SyntheticSet s = threeGroups();
  const ClusteringInputs in{&s.data, nullptr};
  auto one = makeClusteringMethod("PREC+", clusteringConfigFrom(paperConfig(kSmallSchedule)));
  const std::vector<int> z_one = one->cluster(in, 3, 5);
  const auto j_one = nlohmann::json::parse(one->diagnosticsJson());

  Config three = paperConfig(kSmallSchedule);
  three.overlay(Config::parse("{prec_plus: {restarts: 3}}", "test"));
  auto multi = makeClusteringMethod("PREC+", clusteringConfigFrom(three));
  const std::vector<int> z_multi = multi->cluster(in, 3, 5);
  const auto j = nlohmann::json::parse(multi->diagnosticsJson());
  const auto elbo = j.at("restart_final_elbo").get<std::vector<double>>();
  ASSERT_EQ(elbo.size(), 3u);
  // Restart 0 is the single fit exactly; the kept one has the highest final F_nu.
  EXPECT_EQ(elbo[0], j_one.at("restart_final_elbo").at(0).get<double>());
  const int chosen = j.at("chosen_restart").get<int>();
  EXPECT_EQ(chosen, std::max_element(elbo.begin(), elbo.end()) - elbo.begin());
  EXPECT_EQ(j.at("elbo_log").back().at("elbo").get<double>(), elbo[chosen]);
  if (chosen == 0) {
    EXPECT_EQ(z_multi, z_one);
  }
}

TEST(PrecPlus, InputMomentsAreZScoredInputsAndTheirSquares) {
  LabelledSegments d;
  d.num_users = 1;
  d.segment_length = 2;
  d.features.resize(1, 4);  // two segments of two steps
  d.features << 0.5f, -1.0f, 2.0f, 0.0f;
  d.inputs.resize(2, 4);
  d.inputs << 1, 3, 5, 7,  // mean 4, std sqrt(5)
      2, 2, 2, 2;          // constant: carries nothing
  d.user = {0, 0};
  d.segment = {0, 1};
  d.value = {1.0f, 0.0f};
  d.weight = {1.0f, 1.0f};
  const LabelledSegments x = withInputMoments(d);
  ASSERT_EQ(x.featureDim(), 5);
  EXPECT_EQ(x.features.row(0), d.features.row(0));
  const float z0 = static_cast<float>(-3.0 / std::sqrt(5.0));
  EXPECT_NEAR(x.features(1, 0), z0, 1e-6);
  EXPECT_NEAR(x.features(1, 3), -z0, 1e-6);
  EXPECT_NEAR(x.features(1, 1) + x.features(1, 2), 0.0, 1e-6);
  EXPECT_TRUE(x.features.row(2).isZero());
  EXPECT_NEAR(x.features(3, 0), z0 * z0, 1e-6);
  EXPECT_NEAR(x.features(3, 1), 0.2, 1e-6);
  EXPECT_TRUE(x.features.row(4).isZero());
  EXPECT_EQ(x.inputs.size(), 0);
  EXPECT_EQ(x.segment, d.segment);
  EXPECT_EQ(x.value, d.value);
  // The step differences: (2 / sqrt 5)^2 within a segment, 0 at each segment's first step.
  const LabelledSegments xd = withInputMoments(d, true);
  ASSERT_EQ(xd.featureDim(), 7);
  EXPECT_EQ(xd.features.topRows(5), x.features);
  EXPECT_NEAR(xd.features(5, 0), 0.0, 1e-9);
  EXPECT_NEAR(xd.features(5, 1), 0.8, 1e-6);
  EXPECT_NEAR(xd.features(5, 2), 0.0, 1e-9);
  EXPECT_NEAR(xd.features(5, 3), 0.8, 1e-6);
  EXPECT_TRUE(xd.features.row(6).isZero());
  // Segments built without their (s, a) cannot be extended.
  d.inputs.resize(0, 0);
  EXPECT_THROW(withInputMoments(d), Error);
}

// The config value picks PREC+'s input, and cluster() passes it on: without (s, a) the refusal
// names the value that was asked for.
TEST(PrecPlus, FeaturesValueChoosesTheInput) {
  LabelledSegments d = threeGroups().data;
  d.inputs = d.features.topRows(3);
  const Eigen::Index f = d.features.rows(), n = d.inputs.rows();
  EXPECT_EQ(precPlusInput(d, kSprFeatures).features, d.features);
  const LabelledSegments moments = precPlusInput(d, kSprAndInputMoments);
  ASSERT_EQ(moments.features.rows(), f + 2 * n);
  EXPECT_EQ(moments.features, withInputMoments(d, false).features);
  const LabelledSegments differences = precPlusInput(d, kSprAndInputMomentsAndDifferences);
  ASSERT_EQ(differences.features.rows(), f + 3 * n);
  EXPECT_EQ(differences.features, withInputMoments(d, true).features);
  try {
    precPlusInput(d, "raw");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("features: raw is not spr"), std::string::npos);
  }

  d.inputs.resize(0, 0);
  for (const char* value : {kSprAndInputMoments, kSprAndInputMomentsAndDifferences}) {
    Config config = paperConfig(kSmallSchedule);
    config.overlay(Config::parse(msg("{prec_plus: {features: ", value, "}}"), "test"));
    try {
      makeClusteringMethod("PREC+", clusteringConfigFrom(config))->cluster({&d, nullptr}, 3, 0);
      FAIL() << value;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(msg("features: ", value, " needs each step's (s, a)")),
                std::string::npos)
          << e.what();
    }
  }
}

// With the group signal only in the inputs (two noise rows stand for the SPR features), the
// moments let PREC+ find the groups that it cannot find from the features alone.
TEST(PrecPlus, InputMomentsCarryWhatTheFeaturesLack) {
  const SyntheticSet s = threeGroups();
  LabelledSegments noise = s.data;
  noise.inputs = s.data.features;
  noise.features.resize(2, s.data.features.cols());
  std::mt19937 rng(9);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (Eigen::Index i = 0; i < noise.features.size(); ++i) noise.features.data()[i] = n(rng);
  const ClusteringInputs in{&noise, nullptr};
  const std::vector<int> z_spr =
      makeClusteringMethod("PREC+", clusteringConfigFrom(paperConfig(kSmallSchedule)))
          ->cluster(in, 3, 1);
  Config moments = paperConfig(kSmallSchedule);
  moments.overlay(Config::parse("{prec_plus: {features: spr+input-moments}}", "test"));
  const std::vector<int> z_moments =
      makeClusteringMethod("PREC+", clusteringConfigFrom(moments))->cluster(in, 3, 1);
  const double ri_spr = randIndex(z_spr, s.group), ri_moments = randIndex(z_moments, s.group);
  std::printf("rand index: SPR features only %.3f, with input moments %.3f\n", ri_spr, ri_moments);
  // Measured: 0.485 (chance) and 0.894 (the squares add 16 uninformative rows).
  EXPECT_LT(ri_spr, 0.6);
  EXPECT_GE(ri_moments, 0.85);
}

TEST(PrecPlus, ConfigErrorsNameTheKey) {
  const PrecPlusConfig c = precPlusConfigFrom(paperConfig().section("prec_plus"));
  EXPECT_EQ(c.init, kLinearFitInit);
  EXPECT_GE(c.restarts, 1);
  EXPECT_NE(errorOf("{prec_plus: {restarts: 0}}").find("prec_plus.restarts: 0 is not >= 1"),
            std::string::npos);
  EXPECT_NE(errorOf("{prec_plus: {init_l2: 0}}").find("prec_plus.init_l2"), std::string::npos);
  EXPECT_NE(errorOf("{prec_plus: {lr: -1}}").find("prec_plus.lr"), std::string::npos);
  EXPECT_NE(errorOf("{prec_plus: {init: PREC}}").find("prec_plus.init"), std::string::npos);
  EXPECT_NE(errorOf("{prec_plus: {batch: many}}").find("prec_plus.batch"), std::string::npos);
  EXPECT_NE(errorOf("{prec_plus: {features: raw}}").find("prec_plus.features: raw is not spr"),
            std::string::npos)
      << errorOf("{prec_plus: {features: raw}}");
  try {
    precPlusConfigFrom(
        Config::parse("{prec_plus: {init: linear-fit}}", "inline").section("prec_plus"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "config inline: prec_plus.init_l2: missing");
  }
  // An unknown init name fails when the method is built, naming it.
  Config bad = paperConfig("{prec_plus: {init: Spectral}}");
  const SyntheticSet s = threeGroups();
  EXPECT_THROW(makeClusteringMethod("PREC+", clusteringConfigFrom(bad))->cluster({&s.data}, 3, 0),
               Error);
  // A run config without the section still loads (PREC runs); PREC+ refuses, saying why.
  ClusteringConfig none = clusteringConfigFrom(paperConfig());
  none.prec_plus.reset();
  try {
    makeClusteringMethod("PREC+", none);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("prec_plus"), std::string::npos);
  }
}

}  // namespace
}  // namespace prec::learning
