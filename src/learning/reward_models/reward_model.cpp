#include "learning/reward_models/reward_model.h"

#include <algorithm>

#include "util/error.h"
#include "util/ordered_registry.h"

namespace prec::learning {
namespace {

// The PREC paper's order of the welfare comparison, then PREC's ablations (its Table 2).
OrderedRegistry<RewardModelFactory>& registry() {
  static OrderedRegistry<RewardModelFactory> table(
      "reward model", {"Pooled", "Indiv", "RLDHP", "IdEmb", "VPL", "PREC", "PREC-noSPR",
                       "PREC-noLeaky", "PREC-noBoth"});
  return table;
}

// Segments per stepRewards call in segmentScores (bounds the gathered copy).
constexpr int kColumnsPerCall = 8192;

// Copies the steps of segments[first, first + count) of a (rows x S*T) matrix side by side.
nn::Matrix gatherSteps(const nn::Matrix& m, const std::vector<int>& segments, int first, int count,
                       int t) {
  nn::Matrix out(m.rows(), static_cast<nn::Index>(count) * t);
  for (int j = 0; j < count; ++j)
    out.middleCols(static_cast<nn::Index>(j) * t, t) =
        m.middleCols(static_cast<nn::Index>(segments[first + j]) * t, t);
  return out;
}

}  // namespace

int RewardModel::rewardOfUser(int user) const {
  if (user < 0 || user >= numUsers())
    throw Error(msg(name(), ": user ", user, " is not in [0, ", numUsers(), ")"));
  return reward_of_user_[user];
}

int RewardModel::addUser(const RewardModelInputs&, std::uint64_t) {
  throw Error(msg(name(), ": has no rule for a user who was not in the fitted data"));
}

void RewardModel::setRewards(int num_rewards, std::vector<int> reward_of_user) {
  num_rewards_ = num_rewards;
  reward_of_user_ = std::move(reward_of_user);
}

int RewardModel::appendUser(int reward) {
  if (reward < 0 || reward > num_rewards_)
    throw Error(msg(name(), ": new user's reward ", reward, " is not in [0, ", num_rewards_, "]"));
  if (reward == num_rewards_) ++num_rewards_;
  reward_of_user_.push_back(reward);
  return numUsers() - 1;
}

void RewardModel::checkReward(int reward) const {
  if (num_rewards_ == 0) throw Error(msg(name(), ": not fitted"));
  if (reward < 0 || reward >= num_rewards_)
    throw Error(msg(name(), ": reward ", reward, " is not in [0, ", num_rewards_, ")"));
}

void RewardModel::checkFitInputs(const RewardModelInputs& in) const {
  if (in.data == nullptr) throw Error(msg(name(), ": no labelled data given"));
  validate(*in.data);
  if (in.data->num_users < 1) throw Error(msg(name(), ": no user in the labelled data"));
  if (input() == RewardInput::kStateAction) {
    if (in.states == nullptr || in.actions == nullptr)
      throw Error(msg(name(), ": reads the raw state and action, none given"));
    const nn::Index cols = in.data->features.cols();
    if (in.states->cols() != cols || in.actions->cols() != cols)
      throw Error(msg(name(), ": states have ", in.states->cols(), " and actions ",
                      in.actions->cols(), " columns for ", cols, " labelled steps"));
  }
}

bool registerRewardModel(const std::string& name, RewardModelFactory factory) {
  return registry().add(name, std::move(factory));
}

std::vector<std::string> rewardModelNames() {
  return registry().names();
}

std::unique_ptr<RewardModel> makeRewardModel(const std::string& name,
                                             const RewardModelConfig& config) {
  std::string base = name, argument;
  const auto open = name.find('(');
  if (open != std::string::npos) {
    if (name.back() != ')' || open == 0)
      throw Error(msg("reward model '", name, "' is not of the form Name or Name(argument)"));
    base = name.substr(0, open);
    argument = name.substr(open + 1, name.size() - open - 2);
  }
  return registry().get(base, name)(config, argument);
}

void requireNoArgument(const std::string& method, const std::string& argument) {
  if (!argument.empty())
    throw Error(msg("reward model ", method, ": takes no argument, given '", argument, "'"));
}

Eigen::VectorXd segmentScores(RewardModel& model, int reward, const RewardModelInputs& in,
                              const std::vector<int>& segments) {
  if (in.data == nullptr) throw Error(msg(model.name(), ": no labelled data given"));
  const LabelledSegments& d = *in.data;
  const int t = d.segment_length, s_count = d.numSegments();
  for (int s : segments)
    if (s < 0 || s >= s_count)
      throw Error(msg(model.name(), ": segment ", s, " is not in [0, ", s_count, ")"));
  const bool raw = model.input() == RewardInput::kStateAction;
  if (raw && (in.states == nullptr || in.actions == nullptr))
    throw Error(msg(model.name(), ": reads the raw state and action, none given"));
  const int n = static_cast<int>(segments.size());
  const int per_call = std::max(1, kColumnsPerCall / std::max(1, t));
  Eigen::VectorXd out(n);
  const nn::Matrix none;
  for (int first = 0; first < n; first += per_call) {
    const int count = std::min(per_call, n - first);
    const nn::Matrix f = gatherSteps(d.features, segments, first, count, t);
    const nn::Matrix s = raw ? gatherSteps(*in.states, segments, first, count, t) : none;
    const nn::Matrix a = raw ? gatherSteps(*in.actions, segments, first, count, t) : none;
    const nn::Matrix r = model.stepRewards(reward, {f, s, a});
    for (int j = 0; j < count; ++j)
      out[first + j] = r.middleCols(static_cast<nn::Index>(j) * t, t).cast<double>().mean();
  }
  return out;
}

double userLabelAccuracy(RewardModel& model, const RewardModelInputs& in, int user, int* counted) {
  if (in.data == nullptr) throw Error(msg(model.name(), ": no labelled data given"));
  const LabelledSegments& d = *in.data;
  std::vector<int> labels, segments;
  for (int m = 0; m < d.numLabels(); ++m)
    if (d.user[m] == user && d.weight[m] > 0 && d.value[m] != 0.5f) {
      labels.push_back(m);
      segments.push_back(d.segment[m]);
    }
  if (counted) *counted = static_cast<int>(labels.size());
  if (labels.empty()) return 0.0;
  const Eigen::VectorXd scores = segmentScores(model, model.rewardOfUser(user), in, segments);
  int correct = 0;
  for (std::size_t j = 0; j < labels.size(); ++j)
    correct += (scores[static_cast<Eigen::Index>(j)] > 0) == (d.value[labels[j]] == 1.0f);
  return static_cast<double>(correct) / static_cast<double>(labels.size());
}

}  // namespace prec::learning
