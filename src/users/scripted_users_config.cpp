#include "users/scripted_users_config.h"

namespace prec::users {

ScriptedUsersConfig scriptedUsersConfigFrom(const ConfigSection& section) {
  ScriptedUsersConfig c;
  c.pool = section.get<std::string>("pool");
  c.dist = section.get<std::string>("dist");
  c.users = section.get<int>("users");
  c.labels_per_user = section.get<int>("labels_per_user");
  c.noise = section.get<int>("noise");
  c.seed = section.get<std::uint64_t>("seed");
  c.eta = section.get<double>("eta");
  c.config_dir = section.get<std::string>("config_dir");
  c.labels_file = section.get<std::string>("labels_file");
  c.transport = section.get<std::string>("transport");
  c.rate = section.get<double>("rate");
  c.window = section.get<int>("window");
  c.resend_after = section.get<double>("resend_after");
  c.tick = section.get<double>("tick");
  c.wait_for_collector = section.get<bool>("wait_for_collector");
  c.label_prefix = section.get<std::string>("label_prefix");
  section.rejectUnknown();
  if (c.users < 1) section.fail("users", "is not >= 1");
  if (c.labels_per_user < 1) section.fail("labels_per_user", "is not >= 1");
  if (c.noise < 0 || c.noise > 2) section.fail("noise", "is not one of 0, 1, 2");
  if (c.transport != "topic" && c.transport != "service")
    section.fail("transport", "is not one of topic, service");
  if (!(c.rate >= 0)) section.fail("rate", "is not >= 0");
  if (c.window < 1) section.fail("window", "is not >= 1");
  if (!(c.resend_after > 0)) section.fail("resend_after", "is not > 0");
  if (!(c.tick > 0)) section.fail("tick", "is not > 0");
  return c;
}

}  // namespace prec::users
