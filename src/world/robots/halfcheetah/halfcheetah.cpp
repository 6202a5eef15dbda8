// HalfCheetah's simulation: the MJCF, step and reset rules and the health predicate.
#include "world/robot_spec.h"

namespace prec::world {

namespace models {
const char* halfcheetahXml();  // halfcheetah_xml.cpp
}

RobotSpec halfcheetahSpec() {
  RobotSpec s;
  s.name = "halfcheetah";
  s.mjcf = models::halfcheetahXml();
  s.frame_skip = 5;
  s.obs_qpos_skip = 1;  // qvel is not clipped
  s.healthy_reward = 0;
  s.ctrl_cost_weight = 0.1;
  s.qpos_noise = 0.1;
  s.qvel_noise = 0.1;
  s.qvel_noise_gaussian = true;
  // No health rule: HalfCheetah only ends by the 1000-step truncation.
  return s;
}

}  // namespace prec::world
