// Ant's MuJoCo-free facts (built into the robots module): a free base, 27 observations
// (D4RL's 111 without the 84 contact forces), 8 actions, and D4RL's reference returns.
#include "robots/robot_info.h"

namespace prec::robots {

// Observation: qpos[2:] = z, quaternion (w, x, y, z), 8 joint angles; then qvel = linear
// velocity (3), angular velocity (3), 8 joint rates.
RobotInfo antInfo() {
  RobotInfo r;
  r.name = "ant";
  r.order = 3;
  r.obs_dim = 27;
  r.act_dim = 8;
  r.dataset_obs_dims = {111};
  r.obs_ranges = {{kTorsoZ, {0, 1}},           {kTorsoOrientation, {1, 4}},
                  {kJointAngles, {5, 8}},      {kRootVelocity, {13, 3}},
                  {kAngularVelocity, {16, 3}}, {kJointVelocities, {19, 8}}};
  r.free_base = true;
  r.d4rl_random = -325.6;
  r.d4rl_expert = 3879.7;
  r.descriptor_family = DescriptorFamily::kHeading;
  return r;
}

}  // namespace prec::robots
