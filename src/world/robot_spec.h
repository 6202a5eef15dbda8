#pragma once
// The simulation half of a robot: its MJCF, frame skip, observation construction, reward
// weights, reset noise and health predicate, as the Gym/Gymnasium MuJoCo v4 tasks define them
// (docs/robots.md). MujocoEnv runs any of them. Each robot defines its spec in
// src/world/robots/<name>/<name>.cpp as `RobotSpec <name>Spec()`; world/robot_registry.h
// looks them up by the name its robots::RobotInfo carries.
#include <functional>
#include <limits>
#include <string>

#include <mujoco/mujoco.h>

namespace prec::world {

struct RobotSpec {
  std::string name;
  std::string mjcf;
  int frame_skip = 1;
  // Observation: qpos[obs_qpos_skip:] followed by clip(qvel, +-qvel_clip).
  int obs_qpos_skip = 1;
  double qvel_clip = std::numeric_limits<double>::infinity();
  // Reward: dx/dt of qpos[0] + healthy_reward - ctrl_cost_weight * sum(a^2).
  double healthy_reward = 0;
  double ctrl_cost_weight = 0;
  // Reset: qpos0 + U(-qpos_noise, qpos_noise); qvel is U(+-qvel_noise) or qvel_noise * N(0,1).
  double qpos_noise = 0;
  double qvel_noise = 0;
  bool qvel_noise_gaussian = false;
  // False ends the episode (terminated). Empty means the robot never terminates.
  std::function<bool(const mjModel*, const mjData*)> healthy;
};

// The observation layout above, from any mjData of the spec's model (the env, or a planner's
// rollout copy): writes obsDim(spec, m) values to out.
int obsDim(const RobotSpec& spec, const mjModel* m);
void observe(const RobotSpec& spec, const mjModel* m, const mjData* d, double* out);

// Hopper and Walker2d share everything but the model and the health rule: frame skip 4,
// obs qpos[1:] + clip(qvel, 10), reward weights 1 and 1e-3, reset noise U(+-5e-3).
RobotSpec planarWalkerSpec(const std::string& name, std::string mjcf);

}  // namespace prec::world
