#pragma once
// A node's private parameters as a prec::Config, so the core's typed loaders read them exactly
// as they read a YAML file: the parameter tree becomes YAML and Config::parse takes it, naming
// the namespace in its errors ("config ~ of /policy_server: min_labels: missing").
#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "util/config.h"
#include "util/error.h"

namespace prec::ros_params {

inline YAML::Node toYaml(XmlRpc::XmlRpcValue& v, const std::string& where) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i)
        list.push_back(toYaml(v[i], where + "[" + std::to_string(i) + "]"));
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto& [key, value] : v) map[key] = toYaml(value, where + "/" + key);
      return map;
    }
    default:
      throw Error(msg(where, ": a parameter of an unsupported type (date or binary)"));
  }
}

// Every parameter under `pnh`'s namespace; an empty namespace is an empty config.
inline Config privateConfig(const ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue tree;
  const std::string origin = "~ of " + pnh.getNamespace();
  if (!pnh.getParam(pnh.getNamespace(), tree)) return Config::parse("{}", origin);
  YAML::Emitter out;
  out << toYaml(tree, pnh.getNamespace());
  return Config::parse(out.c_str(), origin);
}

}  // namespace prec::ros_params
