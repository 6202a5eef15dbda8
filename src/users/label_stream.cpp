#include "users/label_stream.h"

#include <algorithm>

#include "util/error.h"

namespace prec::users {

std::vector<StreamItem> streamItems(const data::LabelSet& labels, const std::string& prefix) {
  data::validate(labels);
  std::vector<StreamItem> out;
  out.reserve(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    out.push_back(
        {msg(prefix, "-", i), labels.user_ids[labels.user[i]], labels.segment[i], labels.value[i]});
  return out;
}

LabelStream::LabelStream(std::vector<StreamItem> items, StreamConfig config)
    : items_(std::move(items)),
      config_(config),
      state_(items_.size(), State::kUnsent),
      last_sent_(items_.size(), 0.0) {
  if (config_.window < 1) throw Error(msg("stream window ", config_.window, " must be >= 1"));
  if (config_.rate < 0) throw Error(msg("stream rate ", config_.rate, " must be >= 0"));
  if (!(config_.resend_after > 0))
    throw Error(msg("stream resend_after ", config_.resend_after, " must be > 0"));
  for (std::size_t i = 0; i < items_.size(); ++i)
    if (!row_of_.emplace(items_[i].label_id, i).second)
      throw Error(msg("stream: label_id '", items_[i].label_id, "' appears twice"));
  counts_.total = items_.size();
}

std::vector<std::size_t> LabelStream::due(double now) {
  // The bucket holds at most one second of sends, so a stall does not cause a burst.
  if (config_.rate > 0) {
    if (last_now_ >= 0) tokens_ += config_.rate * std::max(0.0, now - last_now_);
    tokens_ = std::min(tokens_, std::max(1.0, config_.rate));
    if (last_now_ < 0) tokens_ = 1;
  }
  last_now_ = now;
  auto allowed = [&] { return config_.rate <= 0 || tokens_ >= 1; };
  auto take = [&](std::size_t row, std::vector<std::size_t>& out) {
    last_sent_[row] = now;
    out.push_back(row);
    if (config_.rate > 0) tokens_ -= 1;
  };
  std::vector<std::size_t> out;
  for (std::size_t row = 0; row < next_ && allowed(); ++row) {
    if (state_[row] != State::kInFlight || now - last_sent_[row] < config_.resend_after) continue;
    take(row, out);
    ++counts_.resent;
  }
  while (next_ < items_.size() && counts_.inFlight() < static_cast<std::size_t>(config_.window) &&
         allowed()) {
    state_[next_] = State::kInFlight;
    take(next_++, out);
    ++counts_.sent;
  }
  return out;
}

bool LabelStream::ack(const std::string& label_id, AckKind kind) {
  const auto it = row_of_.find(label_id);
  if (it == row_of_.end() || state_[it->second] != State::kInFlight) return false;
  const std::size_t row = it->second;
  if (kind == AckKind::kRetry) {
    last_sent_[row] = -config_.resend_after;  // due at the next call
    return true;
  }
  state_[row] = State::kSettled;
  ++settled_;
  if (kind == AckKind::kStored) ++counts_.stored;
  if (kind == AckKind::kDuplicate) ++counts_.duplicate;
  if (kind == AckKind::kRejected) ++counts_.rejected;
  return true;
}

}  // namespace prec::users
