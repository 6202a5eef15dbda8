#include "world/mujoco_handles.h"

#include <cstring>

#include "util/error.h"

namespace prec::world {

ModelPtr loadModelFromString(const std::string& name, const std::string& xml) {
  // mjVFS holds fixed-size name tables (megabytes): keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file = name + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw Error(msg("model ", name, ": cannot create an in-memory file of ", xml.size(), " bytes"));
  }
  const int index = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!model) throw Error(msg("model ", name, ": MJCF does not compile: ", error));
  return ModelPtr(model);
}

DataPtr makeData(const mjModel* model) {
  mjData* data = mj_makeData(model);
  if (!data) throw Error("mj_makeData: out of memory");
  return DataPtr(data);
}

}  // namespace prec::world
