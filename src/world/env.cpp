#include "world/env.h"

#include "util/error.h"
#include "world/mujoco_env.h"

namespace prec::world {

const std::vector<std::string>& envNames() {
  static const std::vector<std::string> kNames = {"hopper", "walker2d", "halfcheetah", "ant"};
  return kNames;
}

std::unique_ptr<Env> makeEnv(const std::string& name) {
  if (name == "hopper") return std::make_unique<MujocoEnv>(hopperSpec());
  if (name == "walker2d") return std::make_unique<MujocoEnv>(walker2dSpec());
  if (name == "halfcheetah") return std::make_unique<MujocoEnv>(halfcheetahSpec());
  if (name == "ant") return std::make_unique<MujocoEnv>(antSpec());
  throw Error(msg("env: value '", name, "' is not one of hopper, walker2d, halfcheetah, ant"));
}

}  // namespace prec::world
