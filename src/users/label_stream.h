#pragma once
// What the scripted-users node sends when: the ROS-free bookkeeping of a label stream into
// the collector. A label is in flight from its first send until its ack; labels not acked
// within resend_after seconds are sent again (same label_id, so the collector stores it once).
// rate > 0 caps sends per second (a token bucket, resends included); rate 0 sends as fast as
// acks allow, i.e. keeps at most `window` labels in flight.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "data/label_io.h"

namespace prec::users {

struct StreamItem {
  std::string label_id;
  std::string user_id;
  std::int64_t segment = 0;  // pool segment row: segment_id "<segment>"
  float value = 0;
};

struct StreamConfig {
  double rate = 0;            // labels per second, 0 = as fast as acks allow
  int window = 200;           // most labels in flight at once
  double resend_after = 1.0;  // s without an ack before a label is sent again
};

enum class AckKind { kStored, kDuplicate, kRejected, kRetry };

struct StreamCounts {
  std::size_t total = 0, sent = 0, resent = 0, stored = 0, duplicate = 0, rejected = 0;
  std::size_t inFlight() const { return sent - stored - duplicate - rejected; }
};

// One item per label of the set; label_id = "<prefix>-<row>", so a replay of the same file
// with the same prefix is idempotent.
std::vector<StreamItem> streamItems(const data::LabelSet& labels, const std::string& prefix);

class LabelStream {
 public:
  LabelStream(std::vector<StreamItem> items, StreamConfig config);

  // Rows of items to send at time `now` (seconds, monotonic): resends first, then new ones.
  std::vector<std::size_t> due(double now);
  // Records an ack; kRetry (a transient store failure) makes the label due again at once.
  // Returns false for a label_id this stream never sent or that was already settled.
  bool ack(const std::string& label_id, AckKind kind);

  bool done() const { return settled_ == items_.size(); }
  const StreamCounts& counts() const { return counts_; }
  const StreamItem& item(std::size_t row) const { return items_[row]; }
  std::size_t size() const { return items_.size(); }

 private:
  enum class State : std::uint8_t { kUnsent, kInFlight, kSettled };
  std::vector<StreamItem> items_;
  StreamConfig config_;
  std::vector<State> state_;
  std::vector<double> last_sent_;
  std::unordered_map<std::string, std::size_t> row_of_;
  std::size_t next_ = 0;  // first never-sent row
  std::size_t settled_ = 0;
  double tokens_ = 0, last_now_ = -1;
  StreamCounts counts_;
};

}  // namespace prec::users
