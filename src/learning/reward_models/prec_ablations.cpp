// PREC-noSPR, PREC-noLeaky and PREC-noBoth: a PREC(K) model (prec_reward_model.cpp) built from
// a changed config. Without SPR, PREC(K) is fitted on a copy of the labelled segments whose
// per-step "features" are the raw (s, a), z-scored with the labelled steps' mean and std, and
// its heads carry a trainable encoder (reward_heads.h, HeadEncoderConfig) of spr:'s shape;
// rewards and new users see (s, a) scaled the same way.
#include "learning/reward_models/prec_ablations.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "learning/reward_models/prec_reward_model.h"
#include "learning/reward_models/reward_model.h"
#include "util/error.h"

namespace prec::learning {
namespace {

constexpr double kMinStd = 1e-6;  // below it a dimension is only centred (as the SPR encoder)

struct Ablation {
  const char* name;
  bool spr;    // the heads read the frozen SPR features
  bool leaky;  // em.nu as configured; otherwise 0
};
constexpr Ablation kAblations[] = {
    {"PREC-noSPR", false, true}, {"PREC-noLeaky", true, false}, {"PREC-noBoth", false, false}};

// Per-dimension z-scoring of [s; a], fitted on the labelled steps.
class StepScaling {
 public:
  void fit(const nn::Matrix& states, const nn::Matrix& actions) {
    obs_dim_ = static_cast<int>(states.rows());
    act_dim_ = static_cast<int>(actions.rows());
    nn::Matrix raw(obs_dim_ + act_dim_, states.cols());
    raw << states, actions;
    const Eigen::VectorXd mu = raw.cast<double>().rowwise().mean();
    const Eigen::VectorXd var =
        (raw.cast<double>().colwise() - mu).array().square().rowwise().mean().matrix();
    mean_ = mu.cast<float>();
    inv_std_.resize(mu.size());
    for (Eigen::Index i = 0; i < mu.size(); ++i) {
      const double sd = std::sqrt(var[i]);
      inv_std_[i] = sd < kMinStd ? 1.0f : static_cast<float>(1.0 / sd);
    }
  }
  // Throws naming `model` when the views do not have the fitted shape.
  nn::Matrix apply(const nn::ConstRef& states, const nn::ConstRef& actions,
                   const std::string& model) const {
    if (states.rows() != obs_dim_ || actions.rows() != act_dim_ || states.cols() != actions.cols())
      throw Error(msg(model, ": states ", states.rows(), "x", states.cols(), " and actions ",
                      actions.rows(), "x", actions.cols(), " do not fit obs_dim ", obs_dim_,
                      ", act_dim ", act_dim_));
    nn::Matrix out(obs_dim_ + act_dim_, states.cols());
    out << states, actions;
    return ((out.colwise() - mean_).array().colwise() * inv_std_.array()).matrix();
  }

 private:
  int obs_dim_ = 0, act_dim_ = 0;
  nn::Vector mean_, inv_std_;
};

class PrecAblation : public RewardModel {
 public:
  PrecAblation(const Ablation& ablation, RewardModelConfig config, int k)
      : ablation_(ablation), k_(k) {
    if (!ablation.leaky) config.clustering.em.nu = 0;
    if (!ablation.spr)
      config.clustering.reward_heads.encoder = {config.spr.hidden, config.spr.latent,
                                                config.spr.dropout};
    prec_ = makeRewardModel(msg("PREC(", k, ")"), config);
  }
  std::string name() const override { return msg(ablation_.name, "(", k_, ")"); }
  RewardInput input() const override {
    return ablation_.spr ? RewardInput::kFeatures : RewardInput::kStateAction;
  }

  void fit(const RewardModelInputs& in, std::uint64_t seed) override {
    checkFitInputs(in);
    if (k_ > in.data->num_users)
      throw Error(msg(name(), ": K ", k_, " is more than the ", in.data->num_users, " users"));
    if (!ablation_.spr) scaling_.fit(*in.states, *in.actions);
    named([&] {
      if (ablation_.spr) {
        prec_->fit(in, seed);
      } else {
        const LabelledSegments raw = rawView(in);
        prec_->fit({&raw, nullptr, nullptr}, seed);
      }
    });
    std::vector<int> reward_of_user(prec_->numUsers());
    for (int u = 0; u < prec_->numUsers(); ++u) reward_of_user[u] = prec_->rewardOfUser(u);
    setRewards(prec_->numRewards(), std::move(reward_of_user));
  }

  nn::Matrix stepRewards(int reward, const StepInputs& x) override {
    checkReward(reward);
    if (ablation_.spr) return named([&] { return prec_->stepRewards(reward, x); });
    const nn::Matrix none, scaled = scaling_.apply(x.states, x.actions, name());
    return named([&] { return prec_->stepRewards(reward, {scaled, none, none}); });
  }

  // A new user goes where PREC's E-step with the heads (and encoder) frozen puts them.
  bool supportsNewUsers() const override { return true; }
  int addUser(const RewardModelInputs& user, std::uint64_t seed) override {
    checkReward(0);
    checkFitInputs(user);
    const int row = named([&] {
      if (ablation_.spr) return prec_->addUser(user, seed);
      const LabelledSegments raw = rawView(user);
      return prec_->addUser({&raw, nullptr, nullptr}, seed);
    });
    return appendUser(prec_->rewardOfUser(row));
  }

 private:
  // The labelled segments with each step's scaled (s, a) in place of its SPR features.
  LabelledSegments rawView(const RewardModelInputs& in) const {
    LabelledSegments raw = *in.data;
    raw.features = scaling_.apply(*in.states, *in.actions, name());
    return raw;
  }
  // Runs f, naming this model in front of an error of the PREC(K) model inside.
  template <typename F>
  auto named(F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const Error& e) {
      throw Error(msg(name(), ": ", e.what()));
    }
  }

  Ablation ablation_;
  int k_ = 0;
  std::unique_ptr<RewardModel> prec_;  // PREC(K) under the changed config
  StepScaling scaling_;                // fitted only without SPR
};

const bool kRegistered = [] {
  for (const Ablation& a : kAblations)
    registerRewardModel(a.name, [a](const RewardModelConfig& c, const std::string& argument) {
      return std::make_unique<PrecAblation>(a, c, parsePrecK(a.name, argument));
    });
  return true;
}();

}  // namespace

const std::vector<std::string>& precAblationNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Ablation& a : kAblations) out.emplace_back(a.name);
    return out;
  }();
  return names;
}

bool isPrecAblation(const std::string& method) {
  const auto& names = precAblationNames();
  return std::find(names.begin(), names.end(), method) != names.end();
}

}  // namespace prec::learning
