#include "world/planner_task.h"

#include <algorithm>
#include <cmath>

#include "world/robot_registry.h"

namespace prec::world {

void ctrlRange(const mjModel* m, std::vector<double>* lo, std::vector<double>* hi) {
  lo->clear();
  hi->clear();
  for (int j = 0; j < m->nu; ++j) {
    const bool limited = m->actuator_ctrllimited[j];
    lo->push_back(limited ? m->actuator_ctrlrange[2 * j] : -1.0);
    hi->push_back(limited ? m->actuator_ctrlrange[2 * j + 1] : 1.0);
  }
}

PlannerTask::PlannerTask(std::string env, TaskWeights weights, TaskStyle style)
    : env_(std::move(env)),
      weights_(weights),
      style_(style),
      spec_(robotSpec(env_)),
      free_base_(robots::robotInfo(env_).free_base) {}

double PlannerTask::tilt(const mjData* d) const {
  if (!free_base_) return d->qpos[2] - style_.lean;
  const double qx = d->qpos[4], qy = d->qpos[5];
  return 2 * (qx * qx + qy * qy);  // 1 - (body z axis . world z axis)
}

double PlannerTask::stepCost(const mjModel* m, const mjData* d, double x_before, double dt,
                             const double* u, const double* u_prev) const {
  const double vx = (d->qpos[0] - x_before) / dt;
  const double lateral = free_base_ ? d->qvel[1] : 0.0;
  const double z = free_base_ ? d->qpos[2] : d->qpos[1];
  const double e_up = tilt(d);
  double usq = 0, dusq = 0;
  for (int i = 0; i < m->nu; ++i) {
    usq += u[i] * u[i];
    dusq += (u[i] - u_prev[i]) * (u[i] - u_prev[i]);
  }
  const double low = std::max(0.0, style_.target_height - z);
  const double dv = vx - style_.target_speed;
  return weights_.vel * dv * dv + weights_.lateral * lateral * lateral +
         weights_.height * low * low + weights_.upright * e_up * e_up +
         weights_.ctrl * style_.ctrl_scale * usq + weights_.smooth * style_.smooth_scale * dusq -
         weights_.progress * vx;
}

bool PlannerTask::healthy(const mjModel* m, const mjData* d) const {
  return !spec_.healthy || spec_.healthy(m, d);
}

bool PlannerTask::overTilted(const mjData* d) const {
  const double z = free_base_ ? d->qpos[2] : d->qpos[1];
  if (weights_.max_height > 0 && !(z <= weights_.max_height)) return true;
  return weights_.max_tilt > 0 && !(std::abs(tilt(d)) <= weights_.max_tilt);
}

}  // namespace prec::world
