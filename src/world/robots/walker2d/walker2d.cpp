// Walker2d's simulation: the MJCF, step and reset rules and the health predicate.
#include "world/robot_spec.h"

namespace prec::world {

namespace models {
const char* walker2dXml();  // walker2d_xml.cpp
}

namespace {
constexpr double kMinZ = 0.8;
constexpr double kMaxZ = 2.0;
constexpr double kMaxAngle = 1.0;
}  // namespace

RobotSpec walker2dSpec() {
  RobotSpec s = planarWalkerSpec("walker2d", models::walker2dXml());
  // Healthy: 0.8 < z < 2.0 and -1 < angle < 1 (comparisons are false for NaN).
  s.healthy = [](const mjModel*, const mjData* d) {
    const double z = d->qpos[1], angle = d->qpos[2];
    return z > kMinZ && z < kMaxZ && angle > -kMaxAngle && angle < kMaxAngle;
  };
  return s;
}

}  // namespace prec::world
