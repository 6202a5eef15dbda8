#pragma once
// The preference collector without ROS: validate a batch, commit the valid labels durably in
// one transaction, and answer every label with an ack. The node only converts messages and
// decides when a batch is full; this class is what the tests and benchmarks drive.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "data/collected_label.h"
#include "data/label_store.h"
#include "data/segment_registry.h"

namespace prec::data {

struct CollectorCounts {
  std::uint64_t stored_total = 0;      // labels in the store (including earlier runs)
  std::uint64_t duplicates_total = 0;  // since this collector started
  std::uint64_t rejected_total = 0;    // since this collector started
  std::uint64_t batches = 0;           // commits since start
  double last_commit_seconds = 0;      // wall time of the last commit
  std::uint64_t commit_failures = 0;   // commits that threw (nothing of those batches stored)
  bool last_commit_ok = true;
  std::string last_error;                                  // what the last failed commit said
  std::map<std::string, std::uint64_t> per_user;           // stored labels per user
  std::map<std::string, std::uint64_t> rejects_by_reason;  // reason code -> count
};

// Reason code of a label refused because the store failed (disk full, I/O error).
inline constexpr const char* kStoreFailure = "store";
// Reason code of a label whose label_id is stored with different content (user, segment or
// value): refused, and resending it gets the same answer. An identical replay is a duplicate.
inline constexpr const char* kConflictReason = "label_id";

class Collector {
 public:
  // Opens (or creates) the store. A store made for another env than the registry's is refused
  // with prec::Error, so one database never mixes envs.
  Collector(const std::string& db_path, SegmentRegistry registry);

  // One ack per label, same order. Acks are returned only after the commit is durable; if the
  // commit fails, every label that would have been stored is acked rejected ("store") and
  // nothing already stored is touched. A stored label_id comes back as a duplicate when the
  // content is the same, else rejected ("label_id") with both contents in the reason.
  std::vector<Ack> ingest(const std::vector<CollectedLabel>& labels);

  CollectorCounts counts() const;
  const LabelStore& store() const { return store_; }
  const SegmentRegistry& registry() const { return registry_; }

 private:
  SegmentRegistry registry_;
  LabelStore store_;
  mutable std::mutex mutex_;  // one batch at a time; guards counts_
  CollectorCounts counts_;
};

}  // namespace prec::data
