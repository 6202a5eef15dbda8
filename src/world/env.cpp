#include "world/env.h"

#include "util/error.h"
#include "world/mujoco_env.h"
#include "world/robot_registry.h"

namespace prec::world {

std::unique_ptr<Env> makeEnv(const std::string& name) {
  const robots::RobotInfo& info = robots::robotInfo(name);
  auto env = std::make_unique<MujocoEnv>(robotSpec(name));
  if (env->obsDim() != info.obs_dim || env->actDim() != info.act_dim)
    throw Error(msg("robot '", name, "': its model gives obs_dim ", env->obsDim(), " / act_dim ",
                    env->actDim(), ", its RobotInfo says ", info.obs_dim, " / ", info.act_dim));
  return env;
}

}  // namespace prec::world
