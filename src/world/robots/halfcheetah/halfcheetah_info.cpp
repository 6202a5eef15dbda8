// HalfCheetah's MuJoCo-free facts (built into the robots module): planar, 17 observations, 6
// actions, and D4RL's reference returns for halfcheetah.
#include "robots/robot_info.h"

namespace prec::robots {

RobotInfo halfcheetahInfo() {
  RobotInfo r = planarRobotInfo("halfcheetah", 6);
  r.order = 2;
  r.d4rl_random = -280.178953;
  r.d4rl_expert = 12135.0;
  r.descriptor_family = DescriptorFamily::kHeading;
  return r;
}

}  // namespace prec::robots
