#pragma once
// YAML configs with inheritance: a file may name `base: other.yaml` (relative to itself);
// its sections are merged key by key over the base's. Every reader of config/*.yaml goes
// through here, so quick.yaml and ci.yaml override paper.yaml the same way everywhere.
#include <string>

#include <yaml-cpp/yaml.h>

namespace prec {

// Throws prec::Error naming the file when it (or a base) cannot be read or parsed.
YAML::Node loadMergedConfig(const std::string& path);

}  // namespace prec
