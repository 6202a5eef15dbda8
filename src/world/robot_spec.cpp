#include "world/robot_spec.h"

#include <algorithm>
#include <utility>

namespace prec::world {

int obsDim(const RobotSpec& spec, const mjModel* m) {
  return m->nq - spec.obs_qpos_skip + m->nv;
}

void observe(const RobotSpec& spec, const mjModel* m, const mjData* d, double* out) {
  int k = 0;
  for (int i = spec.obs_qpos_skip; i < m->nq; ++i) out[k++] = d->qpos[i];
  for (int i = 0; i < m->nv; ++i)
    out[k++] = std::clamp(d->qvel[i], -spec.qvel_clip, spec.qvel_clip);
}

RobotSpec planarWalkerSpec(const std::string& name, std::string mjcf) {
  RobotSpec s;
  s.name = name;
  s.mjcf = std::move(mjcf);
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
