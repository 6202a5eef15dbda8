// Ant's simulation: the MJCF, step and reset rules and the health predicate.
#include <cmath>

#include "world/robot_spec.h"

namespace prec::world {

namespace models {
const char* antXml();  // ant_xml.cpp
}

namespace {
constexpr double kMinZ = 0.2;
constexpr double kMaxZ = 1.0;
}  // namespace

// The observation is D4RL v2's without the 84 contact-force entries: qpos[2:] (13) and qvel
// (14), 27 in all. Without contact forces there is no contact-cost term either, as in Gym's
// Ant with use_contact_forces=False (docs/world.md explains the choice).
RobotSpec antSpec() {
  RobotSpec s;
  s.name = "ant";
  s.mjcf = models::antXml();
  s.frame_skip = 5;
  s.obs_qpos_skip = 2;
  s.healthy_reward = 1.0;
  s.ctrl_cost_weight = 0.5;
  s.qpos_noise = 0.1;
  s.qvel_noise = 0.1;
  s.qvel_noise_gaussian = true;
  // Healthy: the state is finite and 0.2 <= z <= 1.0.
  s.healthy = [](const mjModel* m, const mjData* d) {
    for (int i = 0; i < m->nq; ++i) {
      if (!std::isfinite(d->qpos[i])) return false;
    }
    for (int i = 0; i < m->nv; ++i) {
      if (!std::isfinite(d->qvel[i])) return false;
    }
    return d->qpos[2] >= kMinZ && d->qpos[2] <= kMaxZ;
  };
  return s;
}

}  // namespace prec::world
