#include "world/mujoco_env.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "util/error.h"

namespace prec::world {

namespace {

void copyOut(const mjtNum* src, int n, std::vector<double>& dst) {
  dst.assign(src, src + n);
}

void copyIn(const char* field, const std::string& env, const std::vector<double>& src, int n,
            mjtNum* dst) {
  if (static_cast<int>(src.size()) != n) {
    throw Error(msg("snapshot ", field, ": size ", src.size(), " does not match ", env, "'s ", n));
  }
  std::copy(src.begin(), src.end(), dst);
}

}  // namespace

MujocoEnv::MujocoEnv(RobotSpec spec)
    : spec_(std::move(spec)), model_(loadModelFromString(spec_.name, spec_.mjcf)) {
  data_ = makeData(model_.get());
  obs_dim_ = world::obsDim(spec_, model_.get());
  dt_ = model_->opt.timestep * spec_.frame_skip;
  mj_forward(model_.get(), data_.get());
}

Eigen::VectorXd MujocoEnv::reset(std::uint64_t seed) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> qpos_noise(-spec_.qpos_noise, spec_.qpos_noise);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + qpos_noise(rng);
  if (spec_.qvel_noise_gaussian) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = spec_.qvel_noise * normal(rng);
  } else {
    std::uniform_real_distribution<double> qvel_noise(-spec_.qvel_noise, spec_.qvel_noise);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = qvel_noise(rng);
  }
  mj_forward(m, d);
  step_count_ = 0;
  return observation();
}

void MujocoEnv::checkAction(const Eigen::VectorXd& action) const {
  if (action.size() != model_->nu) {
    throw Error(msg("action: size ", action.size(), " does not match ", spec_.name,
                    "'s action dim ", model_->nu));
  }
  for (int i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      throw Error(msg("action[", i, "]: value ", action[i], " is not finite"));
    }
  }
}

StepResult MujocoEnv::step(const Eigen::VectorXd& action) {
  checkAction(action);
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  double ctrl_sq = 0;
  for (int i = 0; i < m->nu; ++i) {
    const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
    d->ctrl[i] = m->actuator_ctrllimited[i] ? std::clamp(action[i], lo, hi) : action[i];
    ctrl_sq += d->ctrl[i] * d->ctrl[i];
  }
  const double x_before = d->qpos[0];
  for (int k = 0; k < spec_.frame_skip; ++k) mj_step(m, d);
  mj_rnePostConstraint(m, d);
  ++step_count_;

  StepResult r;
  r.obs = observation();
  r.reward =
      (d->qpos[0] - x_before) / dt_ + spec_.healthy_reward - spec_.ctrl_cost_weight * ctrl_sq;
  r.terminated = spec_.healthy && !spec_.healthy(m, d);
  r.truncated = !r.terminated && step_count_ >= maxSteps();
  return r;
}

Eigen::VectorXd MujocoEnv::observation() const {
  Eigen::VectorXd obs(obs_dim_);
  observe(spec_, model_.get(), data_.get(), obs.data());
  return obs;
}

Snapshot MujocoEnv::snapshot() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  Snapshot s;
  s.time = d->time;
  s.step_count = step_count_;
  copyOut(d->qpos, m->nq, s.qpos);
  copyOut(d->qvel, m->nv, s.qvel);
  copyOut(d->act, m->na, s.act);
  copyOut(d->ctrl, m->nu, s.ctrl);
  copyOut(d->qacc_warmstart, m->nv, s.qacc_warmstart);
  return s;
}

void MujocoEnv::restore(const Snapshot& s) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  copyIn("qpos", spec_.name, s.qpos, m->nq, d->qpos);
  copyIn("qvel", spec_.name, s.qvel, m->nv, d->qvel);
  copyIn("act", spec_.name, s.act, m->na, d->act);
  copyIn("ctrl", spec_.name, s.ctrl, m->nu, d->ctrl);
  copyIn("qacc_warmstart", spec_.name, s.qacc_warmstart, m->nv, d->qacc_warmstart);
  d->time = s.time;
  step_count_ = s.step_count;
  // Recompute positions and contacts for readers (tf, markers); stepping does not depend on it.
  mj_forward(m, d);
  std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), d->qacc_warmstart);
  mj_rnePostConstraint(m, d);
}

}  // namespace prec::world
