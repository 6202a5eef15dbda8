#pragma once
// The run config of the tests and benchmarks: the paper's values from config/paper.yaml (the
// only place they live), found through the test-only PREC_TEST_ROOT.
#include <string>

#include "learning/baselines/clustering_method.h"
#include "util/config.h"

namespace prec::learning {

inline Config paperConfig() {
  return Config::load(std::string(PREC_TEST_ROOT) + "/config/paper.yaml");
}
// paper.yaml with `overrides` (YAML text of keys it already has) on top.
inline Config paperConfig(const std::string& overrides) {
  Config c = paperConfig();
  c.overlay(Config::parse(overrides, "test overrides"));
  return c;
}
inline RewardHeadConfig paperRewardHeads() {
  return rewardHeadConfigFrom(paperConfig().section("reward_heads"));
}
inline LeakyEmConfig paperLeakyEm() {
  return leakyEmConfigFrom(paperConfig().section("em"));
}

}  // namespace prec::learning
