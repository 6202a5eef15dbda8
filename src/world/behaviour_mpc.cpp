#include "world/behaviour_mpc.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "util/error.h"

namespace prec::world {

namespace {
std::unique_ptr<LinearPolicy> loadPrior(const Env& env, const std::string& path) {
  if (path.empty()) return nullptr;
  auto p = std::make_unique<LinearPolicy>(loadLinearPolicy(path));
  if (p->env != env.name() || p->obsDim() != env.obsDim() || p->actDim() != env.actDim())
    throw Error(msg(path, ": prior is for ", p->env, " (", p->actDim(), "x", p->obsDim(),
                    "), the env is ", env.name(), " (", env.actDim(), "x", env.obsDim(), ")"));
  return p;
}
}  // namespace

MpcBehaviour::MpcBehaviour(const Env& env, const MpcBehaviourConfig& settings)
    : env_(env.name()),
      settings_(settings),
      prior_(loadPrior(env, settings.prior)),
      planner_(env.model(), env.dt(), settings.planner, prior_.get()),
      task_(std::make_unique<PlannerTask>(env_, settings.weights, TaskStyle{})) {
  ctrlRange(env.model(), &lo_, &hi_);
}

void MpcBehaviour::beginEpisode(std::uint64_t seed) {
  rng_.seed(seed);
  auto uniform = [&](Range r) { return std::uniform_real_distribution<double>(r.lo, r.hi)(rng_); };
  auto logUniform = [&](Range r) {
    if (!(r.lo > 0 && r.hi >= r.lo))
      throw Error(msg("style scale range [", r.lo, ", ", r.hi, "] must be positive and ordered"));
    return std::exp(uniform({std::log(r.lo), std::log(r.hi)}));
  };
  TaskStyle style;
  style.target_speed = uniform(settings_.speed);
  style.target_height = settings_.target_height;
  style.lean = uniform(settings_.lean);
  style.ctrl_scale = logUniform(settings_.ctrl_scale);
  style.smooth_scale = logUniform(settings_.smooth_scale);
  task_ = std::make_unique<PlannerTask>(env_, settings_.weights, style);
  planner_.reset(rng_());
}

Eigen::VectorXd MpcBehaviour::act(Env& env) {
  Eigen::VectorXd a = planner_.act(env.data(), *task_);
  if (settings_.action_noise > 0) {
    std::normal_distribution<double> normal(0.0, settings_.action_noise);
    for (int j = 0; j < a.size(); ++j) a[j] = std::clamp(a[j] + normal(rng_), lo_[j], hi_[j]);
  }
  return a;
}

std::string MpcBehaviour::episodeStyle() const {
  const TaskStyle& s = task_->style();
  return nlohmann::ordered_json{{"target_speed", s.target_speed},
                                {"lean", s.lean},
                                {"ctrl_scale", s.ctrl_scale},
                                {"smooth_scale", s.smooth_scale}}
      .dump();
}

}  // namespace prec::world
