#include "data/collector_config.h"

namespace prec::data {

CollectorConfig collectorConfigFrom(const ConfigSection& section) {
  CollectorConfig c;
  c.db_path = section.get<std::string>("db_path");
  c.segment_pool = section.get<std::string>("segment_pool");
  c.env = section.get<std::string>("env");
  c.batch_max_labels = section.get<int>("batch_max_labels");
  c.batch_max_latency_ms = section.get<int>("batch_max_latency_ms");
  c.queue_size = section.get<int>("queue_size");
  c.stats_period = section.get<double>("stats_period");
  section.rejectUnknown();
  if (c.db_path.empty()) section.fail("db_path", "is empty");
  if (c.batch_max_labels < 1) section.fail("batch_max_labels", "is not >= 1");
  if (c.batch_max_latency_ms < 1) section.fail("batch_max_latency_ms", "is not >= 1");
  if (c.queue_size < 1) section.fail("queue_size", "is not >= 1");
  if (!(c.stats_period > 0)) section.fail("stats_period", "is not > 0");
  return c;
}

}  // namespace prec::data
