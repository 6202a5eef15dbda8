#pragma once
// The policy server's parameters (config/policy_server.yaml documents every key). The node
// turns its private parameter namespace into a Config and reads it here.
#include <string>
#include <vector>

#include "util/config.h"

namespace prec::deploy {

struct PolicyServerConfig {
  std::string bundle_dir;                // bundle served at start-up; "" = the persisted one
  std::vector<std::string> public_keys;  // trusted signing keys (at least one)
  std::string accepted_bundle_dir;       // where the last accepted bundle is kept
  std::string pool;                      // the trajectory pool whose segments users label
  std::string label_store;               // collector's SQLite store for known users; "" = none
  int min_labels = 0;                    // AssignUser refuses fewer labels
  int suggest = 0;                       // next segments suggested when a request asks 0
  int observation_queue_size = 0;
  double observation_poll = 0;  // s the observation thread polls before sleeping
  // Observations answered on the thread that delivers them (no observation thread); for a
  // sim in lockstep in the same nodelet manager or process pair (docs/world.md).
  bool observation_inline = false;
  int action_queue_size = 0;
  int bundle_queue_size = 0;
  double diagnostics_period = 0;           // s
  std::vector<double> latency_buckets_us;  // upper edges of the latency histogram, increasing
  std::string map_frame;                   // frame of the cluster_map markers
  double map_scale = 0;                    // m per unit of map coordinates
  double map_height = 0;                   // z of the map plane (m)
  double sphere_diameter = 0;              // m
};

// Every key is required; throws prec::Error naming the key when one is missing or out of range.
PolicyServerConfig policyServerConfigFrom(const ConfigSection& section);

}  // namespace prec::deploy
