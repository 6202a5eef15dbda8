#pragma once
// A label as the collector receives it: ROS-free mirror of prec_msgs/PreferenceLabel, so the
// store, validation and export are unit-tested without roscore.
#include <cstdint>
#include <string>
#include <vector>

namespace prec::data {

// An unregistered segment shipped inline with its label (prec_msgs/Segment).
struct InlineSegment {
  std::string env;
  std::uint32_t length = 0;
  std::uint32_t state_dim = 0;
  std::uint32_t action_dim = 0;
  std::vector<float> states;       // length * state_dim, row-major
  std::vector<float> actions;      // length * action_dim
  std::vector<float> next_states;  // length * state_dim, or empty
};

struct CollectedLabel {
  std::string label_id;  // idempotency key
  std::string user_id;
  std::string segment_id;  // pool row "<j>"; ignored when has_segment
  float value = 0;         // 0 bad, 0.5 unsure, 1 good
  double stamp = 0;        // header stamp, seconds
  bool has_segment = false;
  InlineSegment segment;
};

// What the collector answers per label (values match prec_msgs/LabelAck).
enum class AckStatus : std::uint8_t { kStored = 0, kDuplicate = 1, kRejected = 2 };

struct Ack {
  std::string label_id;
  AckStatus status = AckStatus::kRejected;
  std::string reason_code;  // the field that failed, e.g. "user_id" ("" unless rejected)
  std::string reason;       // names the field and the value
};

}  // namespace prec::data
