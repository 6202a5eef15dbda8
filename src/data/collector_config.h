#pragma once
// The collector node's private parameters (config/collector.yaml documents every key): the
// node turns its parameter namespace into a Config and reads it here.
#include <string>

#include "util/config.h"

namespace prec::data {

struct CollectorConfig {
  std::string db_path;
  std::string segment_pool;
  std::string env;  // "" accepts the pool's env
  int batch_max_labels = 0;
  int batch_max_latency_ms = 0;
  int queue_size = 0;
  double stats_period = 0;
};
// Every key is required; throws prec::Error naming the key when one is missing or out of range.
CollectorConfig collectorConfigFrom(const ConfigSection& section);

}  // namespace prec::data
