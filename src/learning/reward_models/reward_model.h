#pragma once
// One interface for the reward models of the welfare comparison (the PREC paper's Pooled,
// Indiv, RLDHP, IdEmb, VPL and PREC(K)): each is fitted on the users' good/bad segment labels
// (never ground truth), yields numRewards() per-step rewards (hence IQL policies), and serves
// each user one of them. A registry by name lets the experiment loop over methods; each
// method lives in its own file and registers itself:
//   const bool kRegistered = registerRewardModel("Pooled", &makePooled);
// A name may carry one argument in parentheses, "PREC(3)", passed to the factory as "3".
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "learning/labelled_segments.h"
#include "learning/reward_models/reward_models_config.h"
#include "nn/types.h"

namespace prec::learning {

// Which per-step view of a transition a model's reward reads.
enum class RewardInput {
  kFeatures,     // the frozen SPR features of (s, a)
  kStateAction,  // the raw state and action
};

// What a model is fitted on. Per labelled segment step (data->features' columns, s*T + t) the
// frozen features and, for models on the raw input, the state and action of that step.
struct RewardModelInputs {
  const LabelledSegments* data = nullptr;
  const nn::Matrix* states = nullptr;   // obs_dim x (S*T), or null
  const nn::Matrix* actions = nullptr;  // act_dim x (S*T), or null
};

// n transitions to reward, every view in the same column order. A view the model's input()
// does not read may be 0 x 0 (so relabelling runs the encoder only when a model needs it).
struct StepInputs {
  nn::ConstRef features;  // feature_dim x n
  nn::ConstRef states;    // obs_dim x n
  nn::ConstRef actions;   // act_dim x n
};

class RewardModel {
 public:
  virtual ~RewardModel() = default;
  virtual std::string name() const = 0;
  virtual RewardInput input() const = 0;

  // Fits on the labels with every random draw derived from `seed`; a refit replaces the last.
  virtual void fit(const RewardModelInputs& in, std::uint64_t seed) = 0;

  // Distinct rewards, hence policies: Pooled 1, Indiv N, RLDHP 1, PREC(K) K, IdEmb and VPL N.
  int numRewards() const { return num_rewards_; }
  int numUsers() const { return static_cast<int>(reward_of_user_.size()); }
  // The reward serving user i (a row of the fitted data, or a user added since).
  int rewardOfUser(int user) const;

  // Per-step reward `reward` of each column: 1 x n, dropout off. The reward IQL relabels the
  // pool with; a segment's score is its mean over the segment's steps.
  virtual nn::Matrix stepRewards(int reward, const StepInputs& x) = 0;

  // A user who was not in the fitted data, given that user's labels as user 0 of `user`
  // (num_users = 1). Returns the user's row (then rewardOfUser names the reward serving them).
  // Models without a new-user rule throw.
  virtual bool supportsNewUsers() const { return false; }
  virtual int addUser(const RewardModelInputs& user, std::uint64_t seed);

 protected:
  // Set by fit() and addUser(): the reward count and the reward of each user.
  void setRewards(int num_rewards, std::vector<int> reward_of_user);
  int appendUser(int reward);  // returns the new user's row; reward may be numRewards()
  // Throws naming this model when no fit has run or `reward` is not in [0, numRewards()).
  void checkReward(int reward) const;
  // Throws naming this model when the inputs lack what it reads or disagree in shape.
  void checkFitInputs(const RewardModelInputs& in) const;

 private:
  int num_rewards_ = 0;
  std::vector<int> reward_of_user_;
};

using RewardModelFactory = std::function<std::unique_ptr<RewardModel>(
    const RewardModelConfig& config, const std::string& argument)>;

bool registerRewardModel(const std::string& name, RewardModelFactory factory);
// Registered names in the PREC paper's order (Pooled, Indiv, RLDHP, IdEmb, VPL, PREC, then
// PREC's ablations PREC-noSPR, PREC-noLeaky, PREC-noBoth), then any others alphabetically.
// PREC and its ablations are registered bare; build them as "PREC(K)", "PREC-noSPR(K)".
std::vector<std::string> rewardModelNames();
// "Pooled", "PREC(3)", ... Throws prec::Error naming the method and listing the known ones,
// or naming the argument when the method refuses it.
std::unique_ptr<RewardModel> makeRewardModel(const std::string& name,
                                             const RewardModelConfig& config);
// For factories of methods that take no argument.
void requireNoArgument(const std::string& method, const std::string& argument);

// Each segment's score under `reward`: the mean of its step rewards. Segments index `in`'s
// segments; the result has one entry per listed segment.
Eigen::VectorXd segmentScores(RewardModel& model, int reward, const RewardModelInputs& in,
                              const std::vector<int>& segments);

// The share of user `user`'s labels of `in` (value 0 or 1, weight > 0) that the user's reward
// predicts (segment score > 0 <=> label 1), with `user` a row of the model's users. `counted`
// (optional) receives how many labels counted; 0 labels give 0.
double userLabelAccuracy(RewardModel& model, const RewardModelInputs& in, int user,
                         int* counted = nullptr);

}  // namespace prec::learning
