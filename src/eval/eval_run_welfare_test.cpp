// What each user gets from a trained run, on the committed paper-scale Hopper run, whose three
// clusters were all withheld by the gate: their users get 0, and with the run's policy files the
// counterfactual (had the gate let them through) is reported apart, never mixed into welfare.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "eval/run_welfare.h"
#include "users/descriptors.h"
#include "util/config.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec::eval {
namespace {

const std::string kRun = std::string(PREC_TEST_ROOT) + "/results/runs/hopper_prec3_shifted_s0";
const std::string kBundle = kRun + "/bundle";
const std::string kTruth =
    std::string(PREC_TEST_ROOT) + "/results/runs/hopper_three_groups_s0_labels.h5";

EvalConfig twoEpisodes() {
  EvalConfig c;
  c.rollout_episodes = 2;
  c.segment_length = 50;
  c.egalitarian_fraction = 0.3;
  return c;
}

users::DescriptorConfig hopperDescriptors() {
  const Config c = Config::load(std::string(PREC_TEST_ROOT) + "/config/descriptors.yaml");
  return users::descriptorConfig(users::descriptorsConfigFrom(c.section("descriptors")), "hopper");
}

std::map<int, std::string> runPolicies() {
  std::map<int, std::string> m;
  for (int k = 0; k < 3; ++k) m[k] = kRun + "/iql/policy_" + std::to_string(k) + ".bin";
  return m;
}

TEST(RunWelfare, UsersOfWithheldClustersGetZero) {
  const RunWelfare w = evaluateRunWelfare(kBundle, kTruth, twoEpisodes(), hopperDescriptors(), 0);
  EXPECT_TRUE(w.served.empty());
  EXPECT_EQ(w.withheld, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(w.user_ids.size(), 30u);
  EXPECT_EQ(w.utilities.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(w.welfare.utilitarian, 0.0);
  EXPECT_EQ(w.withheld_users, 0);
  const std::string md = welfareMarkdown(w, "cmd");
  EXPECT_NE(md.find("| 2 (withheld: failed the gate) | 10 | - |"), std::string::npos) << md;
  EXPECT_EQ(md.find("had their cluster's policy"), std::string::npos) << md;
}

TEST(RunWelfare, WithheldPoliciesGiveTheirUsersACounterfactualReportedApart) {
  const RunWelfare w =
      evaluateRunWelfare(kBundle, kTruth, twoEpisodes(), hopperDescriptors(), 0, runPolicies());
  EXPECT_EQ(w.withheld_evaluated, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(w.withheld_phi.size(), 3u);
  EXPECT_EQ(w.withheld_users, 30);
  // These policies stand for hundreds of steps, so they fill segments and their users get
  // something; the served welfare stays 0, since nobody is served.
  EXPECT_GT(w.withheld_welfare.utilitarian, 0.0);
  EXPECT_GE(w.withheld_welfare.utilitarian, w.withheld_welfare.egalitarian);
  EXPECT_EQ(w.welfare.utilitarian, 0.0);
  for (const ExpectedDescriptors& e : w.withheld_phi) EXPECT_GT(e.described, 0);
  const std::string md = welfareMarkdown(w, "cmd");
  for (const std::string needle :
       {"| 0 (withheld: failed the gate; its policy rolled out, not served) | 10 |",
        "| the 30 withheld, had their cluster's policy served them (worst 9; not in the rows "
        "above)"})
    EXPECT_NE(md.find(needle), std::string::npos) << needle << "\n" << md;
}

TEST(RunWelfare, ACounterfactualForAClusterThatIsNotWithheldIsRefused) {
  const std::string e = errorOf([] {
    evaluateRunWelfare(kBundle, kTruth, twoEpisodes(), hopperDescriptors(), 0,
                       {{7, kRun + "/iql/policy_0.bin"}});
  });
  EXPECT_NE(e.find("cluster 7"), std::string::npos) << e;
  EXPECT_NE(e.find("not withheld"), std::string::npos) << e;
}

}  // namespace
}  // namespace prec::eval
