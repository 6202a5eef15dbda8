#pragma once
// The medium and expert tiers: sampling MPC (planner_mppi.h) on a cost whose target speed
// and style are drawn per episode from the tier's ranges, plus Gaussian noise on the
// executed action. Medium differs from expert by a smaller sampling budget, more action
// noise and slower targets (config/pools.yaml).
#include <array>
#include <memory>
#include <random>
#include <string>

#include "world/behaviour.h"
#include "world/linear_policy.h"
#include "world/planner_mppi.h"
#include "world/planner_task.h"

namespace prec::world {

struct Range {
  double lo = 0;
  double hi = 0;
};

struct MpcBehaviourConfig {
  PlannerConfig planner;
  TaskWeights weights;
  double target_height = 0;
  Range speed{1, 1};
  Range lean{0, 0};
  Range ctrl_scale{1, 1};    // drawn log-uniformly
  Range smooth_scale{1, 1};  // drawn log-uniformly
  double action_noise = 0;   // std of the noise added to the executed action (ctrl units)
  std::string prior;         // linear-policy file the planner samples around; empty: none
};

class MpcBehaviour : public Behaviour {
 public:
  MpcBehaviour(const Env& env, const MpcBehaviourConfig& settings);
  void beginEpisode(std::uint64_t seed) override;
  Eigen::VectorXd act(Env& env) override;
  std::string episodeStyle() const override;
  const TaskStyle& style() const { return task_->style(); }

 private:
  std::string env_;
  MpcBehaviourConfig settings_;
  std::unique_ptr<LinearPolicy> prior_;  // before planner_, which points at it
  MppiPlanner planner_;
  std::unique_ptr<PlannerTask> task_;
  std::mt19937_64 rng_;
  std::vector<double> lo_, hi_;
};

}  // namespace prec::world
