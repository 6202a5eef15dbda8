// Hopper's MuJoCo-free facts (built into the robots module): planar, 11 observations, 3
// actions, and D4RL's reference returns for hopper.
#include "robots/robot_info.h"

namespace prec::robots {

RobotInfo hopperInfo() {
  RobotInfo r = planarRobotInfo("hopper", 3);
  r.order = 0;
  r.d4rl_random = -20.272305;
  r.d4rl_expert = 3234.3;
  r.descriptor_family = DescriptorFamily::kGait;
  return r;
}

}  // namespace prec::robots
