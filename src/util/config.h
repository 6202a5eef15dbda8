#pragma once
// The one way to read configuration (docs/conventions.md). A config file is YAML; it may name
// `base: other.yaml` (relative to itself), whose sections it overrides key by key. Every
// default lives in the YAML, never in C++: a typed loader reads each key it needs with
// ConfigSection::get, which fails naming the key and the file when the key is absent.
//
// Typos cannot fall back silently:
//   - a file with a base may only override keys that exist in its base;
//   - each section is read by exactly one typed loader, which ends with rejectUnknown();
//   - config_keys_test loads every config/*.yaml through every loader and fails on a key
//     that nothing read.
#include <map>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "util/error.h"

namespace prec {

class ConfigSection;

class Config {
 public:
  Config();
  // Throws prec::Error naming the file when it (or a base) cannot be read or parsed, or when
  // it overrides a key its base does not have.
  static Config load(const std::string& path);
  // A config from YAML text; `origin` names it in errors (inline overrides, tests).
  static Config parse(const std::string& yaml, const std::string& origin);

  // Overrides keys of this config with `over`'s, key by key, under the same rule as `base:`
  // (every key must already exist). Used for inline YAML overrides (the Learn goal).
  void overlay(const Config& over);

  bool hasSection(const std::string& name) const;
  // Throws naming the section and the file when it is absent.
  ConfigSection section(const std::string& name) const;
  // The whole file as one section, for flat files whose keys sit at the top level (a node's
  // private parameters); its keys are named without a prefix.
  ConfigSection root() const;
  const std::string& path() const;  // the file given to load() (or the origin)

  // Leaves (dotted paths) no loader has read, each with the file it came from.
  std::vector<std::pair<std::string, std::string>> unreadKeys() const;
  // The merged tree, for writing a run's effective config into its manifest.
  std::string dump() const;

 private:
  friend class ConfigSection;
  struct State;
  std::shared_ptr<State> state_;
};

class ConfigSection {
 public:
  const std::string& name() const { return name_; }  // dotted path, e.g. "noise.level1"
  bool has(const std::string& key) const;
  // Required key; throws "config FILE: iql.steps: missing" or "... cannot be read as <type>:
  // VALUE". get<YAML::Node> returns a subtree and marks all of it read.
  template <typename T>
  T get(const std::string& key) const;
  // A nested map, read by its own fields.
  ConfigSection sub(const std::string& key) const;
  // The keys present in this section, in file order.
  std::vector<std::string> keys() const;
  // Throws naming the first key of this section (and the file it came from) that no get/sub
  // call asked for. Every typed loader ends with it.
  void rejectUnknown() const;
  // The file a key of this section came from (after base merging).
  std::string origin(const std::string& key) const;
  // Throws prec::Error "config FILE: section.key: VALUE <why>" for validation in loaders.
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

 private:
  friend class Config;
  ConfigSection(std::shared_ptr<Config::State> state, std::string name, YAML::Node node);
  std::string path(const std::string& key) const { return name_.empty() ? key : name_ + "." + key; }
  void markRead(const std::string& key) const;
  std::string typeError(const std::string& key, const char* type) const;
  std::shared_ptr<Config::State> state_;
  std::string name_;
  YAML::Node node_;
};

// Names a type in errors ("an integer", "a list of numbers").
template <typename T>
const char* configTypeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "true or false";
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>)
    return "a non-negative integer";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else if constexpr (std::is_same_v<T, std::vector<int>>)
    return "a list of integers";
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return "a list of numbers";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return "a list of strings";
  else
    return "the expected type";
}

template <typename T>
T ConfigSection::get(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) throw Error(msg("config ", origin(key), ": ", path(key), ": missing"));
  markRead(key);
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(typeError(key, configTypeName<T>()));
  }
}

}  // namespace prec
