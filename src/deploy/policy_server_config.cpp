#include "deploy/policy_server_config.h"

namespace prec::deploy {

PolicyServerConfig policyServerConfigFrom(const ConfigSection& section) {
  PolicyServerConfig c;
  c.bundle_dir = section.get<std::string>("bundle_dir");
  c.public_keys = section.get<std::vector<std::string>>("public_keys");
  c.accepted_bundle_dir = section.get<std::string>("accepted_bundle_dir");
  c.pool = section.get<std::string>("pool");
  c.label_store = section.get<std::string>("label_store");
  c.min_labels = section.get<int>("min_labels");
  c.suggest = section.get<int>("suggest");
  c.observation_queue_size = section.get<int>("observation_queue_size");
  c.observation_poll = section.get<double>("observation_poll");
  c.observation_inline = section.get<bool>("observation_inline");
  c.action_queue_size = section.get<int>("action_queue_size");
  c.bundle_queue_size = section.get<int>("bundle_queue_size");
  c.diagnostics_period = section.get<double>("diagnostics_period");
  c.latency_buckets_us = section.get<std::vector<double>>("latency_buckets_us");
  c.map_frame = section.get<std::string>("map_frame");
  c.map_scale = section.get<double>("map_scale");
  c.map_height = section.get<double>("map_height");
  c.sphere_diameter = section.get<double>("sphere_diameter");
  section.rejectUnknown();
  if (c.public_keys.empty()) section.fail("public_keys", "is empty (need a trusted key)");
  for (const std::string& k : c.public_keys)
    if (k.empty()) section.fail("public_keys", "holds an empty path");
  if (c.accepted_bundle_dir.empty()) section.fail("accepted_bundle_dir", "is empty");
  if (c.pool.empty()) section.fail("pool", "is empty (need the pool the users label)");
  if (c.min_labels < 1) section.fail("min_labels", "is not >= 1");
  if (c.suggest < 0) section.fail("suggest", "is not >= 0");
  if (c.observation_queue_size < 1) section.fail("observation_queue_size", "is not >= 1");
  if (!(c.observation_poll >= 0) || c.observation_poll > 1)
    section.fail("observation_poll", "is not in [0, 1] s");
  if (c.action_queue_size < 1) section.fail("action_queue_size", "is not >= 1");
  if (c.bundle_queue_size < 1) section.fail("bundle_queue_size", "is not >= 1");
  if (!(c.diagnostics_period > 0)) section.fail("diagnostics_period", "is not > 0");
  if (c.latency_buckets_us.empty()) section.fail("latency_buckets_us", "is empty");
  for (std::size_t i = 0; i < c.latency_buckets_us.size(); ++i)
    if (!(c.latency_buckets_us[i] > 0) ||
        (i > 0 && !(c.latency_buckets_us[i] > c.latency_buckets_us[i - 1])))
      section.fail("latency_buckets_us", "is not a list of increasing positive edges");
  if (c.map_frame.empty()) section.fail("map_frame", "is empty");
  if (!(c.map_scale > 0)) section.fail("map_scale", "is not > 0");
  if (!(c.sphere_diameter > 0)) section.fail("sphere_diameter", "is not > 0");
  return c;
}

}  // namespace prec::deploy
