// Registered as "PREC"; built as "PREC(K)". fit() runs fitPrec (the em.init clustering
// method's initial z, then leaky EM) with K clusters; the reward heads are PREC's own.
#include "learning/reward_models/prec_reward_model.h"

#include "learning/leaky_em.h"
#include "learning/prec_fit.h"
#include "util/error.h"

namespace prec::learning {
namespace {

class PrecRewardModel : public RewardModel {
 public:
  PrecRewardModel(const ClusteringConfig& config, int k) : config_(config), k_(k) {}
  PrecRewardModel(RewardHeads heads, std::vector<int> z)
      : k_(heads.numClusters()), heads_(std::move(heads)) {
    for (std::size_t i = 0; i < z.size(); ++i)
      if (z[i] < 0 || z[i] >= k_)
        throw Error(msg(name(), ": user ", i, "'s cluster ", z[i], " is not in [0, ", k_, ")"));
    setRewards(k_, std::move(z));
  }
  std::string name() const override { return msg("PREC(", k_, ")"); }
  RewardInput input() const override { return RewardInput::kFeatures; }

  void fit(const RewardModelInputs& in, std::uint64_t seed) override {
    checkFitInputs(in);
    if (k_ > in.data->num_users)
      throw Error(msg(name(), ": K ", k_, " is more than the ", in.data->num_users, " users"));
    PrecFit fit = fitPrec(*in.data, k_, seed, config_.reward_heads, config_.em,
                          *makeClusteringMethod(config_.em.init, config_));
    heads_ = std::move(fit.heads);
    setRewards(k_, std::move(fit.em.z));
  }

  nn::Matrix stepRewards(int reward, const StepInputs& x) override {
    checkReward(reward);
    const int dim = heads_.inputDim();
    if (x.features.rows() != dim)
      throw Error(
          msg(name(), ": features have ", x.features.rows(), " rows, the heads take ", dim));
    return heads_.stepRewards(reward, x.features);
  }

  bool supportsNewUsers() const override { return true; }
  int addUser(const RewardModelInputs& user, std::uint64_t) override {
    checkReward(0);
    checkFitInputs(user);
    if (user.data->num_users != 1)
      throw Error(msg(name(), ": a new user's data holds ", user.data->num_users, " users, not 1"));
    return appendUser(assignNewUser(heads_, *user.data).cluster);
  }

 private:
  ClusteringConfig config_;
  int k_ = 0;
  RewardHeads heads_;
};

}  // namespace

int parsePrecK(const std::string& method, const std::string& argument) {
  std::size_t used = 0;
  int k = 0;
  try {
    k = std::stoi(argument, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (argument.empty() || used != argument.size() || k < 1)
    throw Error(msg("reward model ", method, "(K): K '", argument, "' is not an integer >= 1"));
  return k;
}

namespace {

const bool kRegistered =
    registerRewardModel("PREC", [](const RewardModelConfig& c, const std::string& argument) {
      return std::make_unique<PrecRewardModel>(c.clustering, parsePrecK("PREC", argument));
    });

}  // namespace

std::unique_ptr<RewardModel> precRewardModel(RewardHeads heads, std::vector<int> z) {
  return std::make_unique<PrecRewardModel>(std::move(heads), std::move(z));
}

}  // namespace prec::learning
