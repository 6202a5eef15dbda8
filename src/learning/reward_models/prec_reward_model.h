#pragma once
// PREC(K) behind the reward-model interface: a thin adapter over PREC's trained reward heads
// and its final assignment. Reward k is cluster k's ensemble mean logit (the reward the
// pipeline relabels the pool with); user i is served reward z_i; a new user is assigned by
// the E-step on their labels with the heads frozen (assignNewUser).
#include <memory>
#include <string>
#include <vector>

#include "learning/reward_heads.h"
#include "learning/reward_models/reward_model.h"

namespace prec::learning {

// Wraps heads PREC has already fitted (e.g. the pipeline's) with the users' clusters z
// (one per user, each in [0, K)). Throws naming the user whose cluster is out of range.
std::unique_ptr<RewardModel> precRewardModel(RewardHeads heads, std::vector<int> z);

// The K of "method(K)" from its argument; throws prec::Error naming the method and the
// argument when it is not an integer >= 1 (PREC and its ablations share this rule).
int parsePrecK(const std::string& method, const std::string& argument);

}  // namespace prec::learning
