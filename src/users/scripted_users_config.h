#pragma once
// scripted_users_node's private parameters (config/scripted_users.yaml documents every key):
// the node turns its parameter namespace into a Config and reads it here.
#include <cstdint>
#include <string>

#include "util/config.h"

namespace prec::users {

struct ScriptedUsersConfig {
  std::string pool;
  std::string dist;
  int users = 0;
  int labels_per_user = 0;
  int noise = 0;
  std::uint64_t seed = 0;
  double eta = 0;
  std::string config_dir;
  std::string labels_file;
  std::string transport;  // topic | service
  double rate = 0;
  int window = 0;
  double resend_after = 0;
  double tick = 0;
  bool wait_for_collector = false;
  std::string label_prefix;
};
// Every key is required; throws prec::Error naming the key when one is missing or out of range.
ScriptedUsersConfig scriptedUsersConfigFrom(const ConfigSection& section);

}  // namespace prec::users
