#include "data/label_validation.h"

#include <cmath>
#include <vector>

#include "util/error.h"

namespace prec::data {
namespace {

// An episode ends after 1000 steps, so no segment is longer.
constexpr std::uint32_t kMaxSegmentLength = 1000;
// Keeps a hostile label_id from bloating the store and every message that quotes it.
constexpr std::size_t kMaxLabelIdLength = 256;
// Quoted values are cut so a reject reason stays one readable line.
constexpr std::size_t kMaxQuoted = 80;

std::string quoted(const std::string& s) {
  if (s.size() <= kMaxQuoted) return "'" + s + "'";
  return "'" + s.substr(0, kMaxQuoted) + "...' (" + std::to_string(s.size()) + " chars)";
}

bool userIdChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-';
}

Rejection reject(std::string code, std::string message) {
  return Rejection{std::move(code), std::move(message)};
}

std::optional<Rejection> checkArray(const std::string& field, const std::vector<float>& values,
                                    std::size_t expected, bool may_be_empty) {
  if (!(may_be_empty && values.empty()) && values.size() != expected) {
    return reject(field, msg(field, ": has ", values.size(), " floats, expected ", expected,
                             may_be_empty ? " or 0" : ""));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return reject(field, msg(field, "[", i, "] = ", values[i], " is not finite"));
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Rejection> validateUserId(const std::string& user_id) {
  if (user_id.empty()) return reject("user_id", "user_id: is empty (need 1-64 characters)");
  if (user_id.size() > kMaxUserIdLength) {
    return reject("user_id", msg("user_id: ", quoted(user_id), " has ", user_id.size(),
                                 " characters, more than ", kMaxUserIdLength));
  }
  for (std::size_t i = 0; i < user_id.size(); ++i) {
    if (!userIdChar(user_id[i])) {
      return reject("user_id", msg("user_id: ", quoted(user_id), " has character code ",
                                   static_cast<int>(static_cast<unsigned char>(user_id[i])),
                                   " at position ", i, ", not one of [A-Za-z0-9_.-]"));
    }
  }
  return std::nullopt;
}

std::optional<Rejection> validateValue(float value) {
  if (!std::isfinite(value)) return reject("value", msg("value: ", value, " is not finite"));
  if (value != 0.0f && value != 0.5f && value != 1.0f) {
    return reject("value", msg("value: ", value, " is not one of 0, 0.5, 1"));
  }
  return std::nullopt;
}

std::optional<Rejection> validateInlineSegment(const InlineSegment& s,
                                               const SegmentRegistry& registry) {
  if (s.env != registry.env()) {
    return reject("segment.env", msg("segment.env: ", quoted(s.env),
                                     " is not the collector's env '", registry.env(), "'"));
  }
  if (s.state_dim != registry.obsDim()) {
    return reject("segment.state_dim", msg("segment.state_dim: ", s.state_dim, " is not ",
                                           registry.env(), "'s ", registry.obsDim()));
  }
  if (s.action_dim != registry.actDim()) {
    return reject("segment.action_dim", msg("segment.action_dim: ", s.action_dim, " is not ",
                                            registry.env(), "'s ", registry.actDim()));
  }
  if (s.length == 0 || s.length > kMaxSegmentLength) {
    return reject("segment.length",
                  msg("segment.length: ", s.length, " is not in 1..", kMaxSegmentLength));
  }
  const std::size_t n_states = std::size_t{s.length} * s.state_dim;
  const std::size_t n_actions = std::size_t{s.length} * s.action_dim;
  if (auto r = checkArray("segment.states", s.states, n_states, false)) return r;
  if (auto r = checkArray("segment.actions", s.actions, n_actions, false)) return r;
  if (auto r = checkArray("segment.next_states", s.next_states, n_states, true)) return r;
  return std::nullopt;
}

std::optional<Rejection> validateLabel(const CollectedLabel& label,
                                       const SegmentRegistry& registry) {
  if (label.label_id.empty()) return reject("label_id", "label_id: is empty");
  if (label.label_id.size() > kMaxLabelIdLength) {
    return reject("label_id",
                  msg("label_id: ", quoted(label.label_id), " has ", label.label_id.size(),
                      " characters, more than ", kMaxLabelIdLength));
  }
  if (auto r = validateUserId(label.user_id)) return r;
  if (auto r = validateValue(label.value)) return r;
  if (label.has_segment) return validateInlineSegment(label.segment, registry);
  if (!registry.known(label.segment_id)) {
    const std::uint64_t n = registry.segmentCount();
    const std::string range = n == 0 ? std::string("it has no segments")
                                     : msg("ids \"0\"..\"", n - 1, "\" of ", n, " segments");
    return reject("segment_id", msg("segment_id: ", quoted(label.segment_id),
                                    " is not in the registered pool (", range, ")"));
  }
  return std::nullopt;
}

}  // namespace prec::data
