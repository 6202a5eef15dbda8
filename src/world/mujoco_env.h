#pragma once
// The one Env implementation: steps a RobotSpec's MuJoCo model as Gym's MuJoCo tasks do
// (ctrl, frame_skip x mj_step, mj_rnePostConstraint) and applies the spec's rules.
#include "world/env.h"
#include "world/mujoco_handles.h"
#include "world/robot_spec.h"

namespace prec::world {

class MujocoEnv : public Env {
 public:
  explicit MujocoEnv(RobotSpec spec);

  const std::string& name() const override { return spec_.name; }
  int obsDim() const override { return obs_dim_; }
  int actDim() const override { return model_->nu; }
  double dt() const override { return dt_; }

  Eigen::VectorXd reset(std::uint64_t seed) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Eigen::VectorXd observation() const override;

  Snapshot snapshot() const override;
  void restore(const Snapshot& s) override;

  const mjModel* model() const override { return model_.get(); }
  mjData* data() override { return data_.get(); }
  double xPosition() const override { return data_->qpos[0]; }

  int stepCount() const { return step_count_; }

 private:
  void checkAction(const Eigen::VectorXd& action) const;

  RobotSpec spec_;
  ModelPtr model_;
  DataPtr data_;
  int obs_dim_ = 0;
  double dt_ = 0;
  int step_count_ = 0;
};

}  // namespace prec::world
