#pragma once
// The planner's running cost for one robot: what "good behaviour" means to the sampling MPC.
// Every env shares one form, with per-env weights (config/pools.yaml):
//   c_t = w_vel (v_x - v*)^2 + w_lat v_y^2 + w_height max(0, z* - z)^2
//       + w_upright e_up^2 + w_ctrl |u|^2 + w_smooth |u - u_prev|^2 - w_progress v_x
// where v* is the episode's target speed, z* a target torso height, and e_up the tilt:
// the pitch angle minus the episode's lean for the planar robots, 1 - (body z . world z)
// for the ant. A rollout that breaks the robot's health rule stops and pays fall_penalty for
// every remaining horizon step, so falling always costs more than walking; a step tilted past
// max_tilt pays fall_penalty once and the rollout continues.
#include <cstdint>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "world/robot_spec.h"

namespace prec::world {

struct TaskWeights {
  double vel = 1;
  double lateral = 0;
  double height = 0;
  double upright = 0;
  double ctrl = 0;
  double smooth = 0;
  double fall_penalty = 100;
  // A tilt |e_up| above this costs fall_penalty per step in the planner even when the
  // robot's own rule allows it (halfcheetah never terminates but cannot recover from lying
  // on its back within a horizon); 0 disables it.
  double max_tilt = 0;
  // A torso higher than this costs fall_penalty per step in the planner (the ant's rule
  // ends the episode above 1.0 m, and a jump that the coarse planning model lands in time
  // often does not in the env); 0 disables it.
  double max_height = 0;
  // Linear reward on forward speed (the env's own forward term): keeps pushing past v*
  // when the quadratic tracking term alone would settle for a slow, safe gait.
  double progress = 0;
};

// One episode's goal and style: drawn per episode so the pool covers descriptor space.
struct TaskStyle {
  double target_speed = 1;   // m/s along +x
  double target_height = 0;  // m, torso height below which the height term applies
  double lean = 0;           // rad, preferred pitch (planar robots)
  double ctrl_scale = 1;     // multiplies w_ctrl (energy-thrifty vs forceful gaits)
  double smooth_scale = 1;   // multiplies w_smooth (smooth vs jerky gaits)
};

class PlannerTask {
 public:
  PlannerTask(std::string env, TaskWeights weights, TaskStyle style);

  const std::string& env() const { return env_; }
  const TaskWeights& weights() const { return weights_; }
  const TaskStyle& style() const { return style_; }
  const RobotSpec& spec() const { return spec_; }
  // Cost of one env step that moved the torso from x_before; u and u_prev have model->nu.
  double stepCost(const mjModel* m, const mjData* d, double x_before, double dt, const double* u,
                  const double* u_prev) const;
  // The robot's own health rule (world/robots/<name>/<name>.cpp; true when it has none).
  bool healthy(const mjModel* m, const mjData* d) const;
  // |e_up| beyond max_tilt or the torso above max_height (when set): a planner-only fall. The
  // rollout goes on and pays fall_penalty for each such step, so a robot that is already tilted
  // still ranks its candidates by how fast they bring it back (a rollout stopped at once would give
  // every candidate the same cost, and their mean is "do nothing").
  bool overTilted(const mjData* d) const;

 private:
  double tilt(const mjData* d) const;  // e_up

  std::string env_;
  TaskWeights weights_;
  TaskStyle style_;
  RobotSpec spec_;
  bool free_base_;  // free joint (x, y, z, quaternion), else planar (x, z, pitch)
};

// Each actuator's ctrlrange ([-1, 1] when the actuator is not limited).
void ctrlRange(const mjModel* m, std::vector<double>* lo, std::vector<double>* hi);

}  // namespace prec::world
