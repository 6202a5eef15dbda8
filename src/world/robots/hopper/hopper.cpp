// Hopper's simulation: the MJCF, step and reset rules and the health predicate.
#include <cmath>

#include "world/robot_spec.h"

namespace prec::world {

namespace models {
const char* hopperXml();  // hopper_xml.cpp
}

namespace {
constexpr double kMinZ = 0.7;
constexpr double kMaxAngle = 0.2;
constexpr double kStateBound = 100;
}  // namespace

RobotSpec hopperSpec() {
  RobotSpec s = planarWalkerSpec("hopper", models::hopperXml());
  // Healthy: z > 0.7, |angle| < 0.2, and every entry of state[2:] = (qpos, qvel)[2:] inside
  // (-100, 100) (which also rejects NaN).
  s.healthy = [](const mjModel* m, const mjData* d) {
    for (int i = 2; i < m->nq; ++i) {
      if (!(std::abs(d->qpos[i]) < kStateBound)) return false;
    }
    for (int i = 0; i < m->nv; ++i) {
      if (!(std::abs(d->qvel[i]) < kStateBound)) return false;
    }
    return d->qpos[1] > kMinZ && std::abs(d->qpos[2]) < kMaxAngle;
  };
  return s;
}

}  // namespace prec::world
