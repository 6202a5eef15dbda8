#pragma once
// Every rule a label must pass before it is stored (docs/collector.md). A failure names the field
// and the value; reason codes are the field names so the collector can count rejects by reason.
#include <optional>
#include <string>

#include "data/collected_label.h"
#include "data/segment_registry.h"

namespace prec::data {

struct Rejection {
  std::string code;     // field that failed: label_id, user_id, segment_id, value, segment.*
  std::string message;  // e.g. "value: 0.7 is not one of 0, 0.5, 1"
};

constexpr std::size_t kMaxUserIdLength = 64;

// nullopt when the label is valid for this registry.
std::optional<Rejection> validateLabel(const CollectedLabel& label,
                                       const SegmentRegistry& registry);

// The single rules, exposed for the tests and for other ingest paths.
std::optional<Rejection> validateUserId(const std::string& user_id);
std::optional<Rejection> validateValue(float value);
std::optional<Rejection> validateInlineSegment(const InlineSegment& segment,
                                               const SegmentRegistry& registry);

}  // namespace prec::data
