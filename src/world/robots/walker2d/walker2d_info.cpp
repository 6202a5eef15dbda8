// Walker2d's MuJoCo-free facts (built into the robots module): planar, 17 observations, 6
// actions, and D4RL's reference returns for walker2d.
#include "robots/robot_info.h"

namespace prec::robots {

RobotInfo walker2dInfo() {
  RobotInfo r = planarRobotInfo("walker2d", 6);
  r.order = 1;
  r.d4rl_random = 1.629008;
  r.d4rl_expert = 4592.3;
  r.descriptor_family = DescriptorFamily::kGait;
  return r;
}

}  // namespace prec::robots
