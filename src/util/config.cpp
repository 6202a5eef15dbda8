#include "util/config.h"

#include <filesystem>

#include "util/error.h"

namespace prec {

YAML::Node loadMergedConfig(const std::string& path) {
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(msg("config ", path, ": ", e.what()));
  }
  if (!node["base"]) return node;
  const std::filesystem::path base =
      std::filesystem::path(path).parent_path() / node["base"].as<std::string>();
  YAML::Node merged = loadMergedConfig(base.string());
  for (const auto& section : node) {
    const std::string key = section.first.as<std::string>();
    if (key == "base") continue;
    if (section.second.IsMap() && merged[key] && merged[key].IsMap()) {
      for (const auto& kv : section.second) merged[key][kv.first.as<std::string>()] = kv.second;
    } else {
      merged[key] = section.second;
    }
  }
  return merged;
}

}  // namespace prec
