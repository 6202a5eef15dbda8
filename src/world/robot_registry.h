#pragma once
// The robot registry's simulation half, keyed by the names robots/robot_info.h registers. The
// built-in robots are the folders under src/world/robots/: the build lists them, and each
// folder's <name>.cpp defines `RobotSpec <name>Spec()` (docs/robots.md).
#include <string>

#include "robots/robot_info.h"
#include "world/robot_spec.h"

namespace prec::world {

// The robot's simulation spec; throws robots::unknownRobot(name) when there is none.
const RobotSpec& robotSpec(const std::string& name);

// Registers both halves of a robot at run time (a test's toy robot, a plug-in). Throws
// prec::Error when the two names differ, the name is taken or the info is invalid. makeEnv
// checks the model's dims against the info.
void registerRobot(robots::RobotInfo info, RobotSpec spec);

}  // namespace prec::world
