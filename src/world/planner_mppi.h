#pragma once
// Sampling MPC on the MuJoCo model itself: MPPI over a short horizon with the controls
// parameterised by a few knots (linear in between). Each env step it perturbs the nominal
// knots with Gaussian noise, rolls every candidate out in a private copy of the model
// (one mjData per worker thread), weights candidates by exp(-(S - S_min) / lambda) with
// lambda = temperature * (S of the best quarter - S_min), and moves the nominal to the weighted
// mean. The nominal is then shifted by one env step: the warm start for the next call. temperature
// -> 0 is predictive sampling (keep the best candidate).
// With a prior policy the knots are a residual: every rollout step applies
// clip(prior(obs_t) + knots(t)), so the rollouts are closed-loop around the prior and the
// nominal (candidate 0, residual zero at the start) is the prior itself.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "world/linear_policy.h"
#include "world/mujoco_handles.h"
#include "world/planner_task.h"
#include "world/rollout_workers.h"

namespace prec::world {

struct PlannerConfig {
  int horizon = 60;          // env steps looked ahead
  int knots = 5;             // control knots spread over the horizon
  int samples = 32;          // rollouts per planning step, the nominal included
  double noise = 0.3;        // knot perturbation std, as a fraction of the ctrl half-range
  double temperature = 0.1;  // MPPI lambda relative to the cost spread
  int substeps = 0;          // mj_steps per env step when planning; 0: the env's frame skip
  bool euler = false;        // plan with the (cheaper) Euler integrator
  // Around a prior: the warm-started residual is multiplied by this each env step. Without it
  // the kept best-of-N residual is a random walk that drifts away from the prior's gait.
  double residual_decay = 1;
  int threads = 2;
};

class MppiPlanner {
 public:
  // env_model is copied (and coarsened as the config says); env_dt is the env step.
  // prior (may be null) must outlive the planner.
  MppiPlanner(const mjModel* env_model, double env_dt, const PlannerConfig& config,
              const LinearPolicy* prior = nullptr);

  const PlannerConfig& config() const { return config_; }
  // Clears the plan (zero controls) and reseeds the sampling noise.
  void reset(std::uint64_t seed);
  // One MPPI step from the state in d (the env's data); returns the control to apply now.
  Eigen::VectorXd act(const mjData* d, const PlannerTask& task);
  double lastBestCost() const { return best_cost_; }
  // The warm-started plan for the next call (knots x nu; a residual when there is a prior).
  const std::vector<double>& nominal() const { return nominal_; }

 private:
  void rollout(int sample, int worker, const mjData* start, const PlannerTask& task);
  // Control j at env step s of the plan with the given knots (knots_ x nu, row-major).
  double control(const double* knots, double s, int j) const;
  // The prior's action at state d into base (zeros without a prior).
  void priorAction(const mjData* d, const PlannerTask& task, double* obs, double* base) const;

  PlannerConfig config_;
  ModelPtr model_;
  std::vector<DataPtr> data_;  // one per worker
  int nu_;
  double env_dt_;
  double knot_spacing_;  // env steps between knots
  std::vector<double> lo_, hi_;
  std::vector<double> residual_lo_, residual_hi_;  // the knots' clip range
  const LinearPolicy* prior_;
  std::vector<double> nominal_;     // knots x nu
  std::vector<double> candidates_;  // samples x knots x nu
  std::vector<double> costs_;
  std::vector<double> last_ctrl_;  // the previous executed control (smoothness term)
  std::mt19937_64 rng_;
  double best_cost_ = 0;
  RolloutWorkers workers_;
};

}  // namespace prec::world
