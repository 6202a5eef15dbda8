#include "world/robot_spec.h"

namespace prec::world {

RobotSpec planarWalkerSpec(const std::string& name, const char* xml) {
  RobotSpec s;
  s.name = name;
  s.xml = xml;
  s.frame_skip = 4;
  s.obs_qpos_skip = 1;
  s.qvel_clip = 10;
  s.healthy_reward = 1.0;
  s.ctrl_cost_weight = 1e-3;
  s.qpos_noise = 5e-3;
  s.qvel_noise = 5e-3;
  return s;
}

}  // namespace prec::world
