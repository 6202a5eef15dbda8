#pragma once
// Owning handles for MuJoCo's C structs, and loading a model from an in-memory MJCF string
// (the robots are embedded in the library, so no install path is needed).
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace prec::world {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles MJCF text; throws prec::Error with MuJoCo's compiler message on failure.
// `name` labels the model in that message.
ModelPtr loadModelFromString(const std::string& name, const std::string& xml);
DataPtr makeData(const mjModel* model);

}  // namespace prec::world
