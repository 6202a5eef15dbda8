#include "data/collector.h"

#include <chrono>
#include <optional>

#include "data/label_validation.h"
#include "util/error.h"

namespace prec::data {
namespace {

void requireMeta(LabelStore& store, const std::string& key, const std::string& value) {
  const auto found = store.meta(key);
  if (!found) {
    store.setMeta(key, value);
  } else if (*found != value) {
    throw Error(msg("label store ", store.path(), ": holds labels with ", key, " '", *found,
                    "', the segment pool has '", value, "'"));
  }
}

// A label's content: what its label_id stands for. The stamp is not part of it (a sender that
// resends stamps the message anew).
bool sameContent(const CollectedLabel& a, const CollectedLabel& b) {
  if (a.user_id != b.user_id || a.value != b.value || a.has_segment != b.has_segment) return false;
  if (!a.has_segment) return a.segment_id == b.segment_id;
  const InlineSegment &x = a.segment, &y = b.segment;
  return x.env == y.env && x.length == y.length && x.state_dim == y.state_dim &&
         x.action_dim == y.action_dim && x.states == y.states && x.actions == y.actions &&
         x.next_states == y.next_states;
}

std::string describeContent(const CollectedLabel& l) {
  if (!l.has_segment)
    return msg("user_id '", l.user_id, "', segment_id '", l.segment_id, "', value ", l.value);
  return msg("user_id '", l.user_id, "', inline ", l.segment.env, " segment of length ",
             l.segment.length, ", value ", l.value);
}

}  // namespace

Collector::Collector(const std::string& db_path, SegmentRegistry registry)
    : registry_(std::move(registry)), store_(db_path) {
  requireMeta(store_, "env", registry_.env());
  requireMeta(store_, "obs_dim", std::to_string(registry_.obsDim()));
  requireMeta(store_, "act_dim", std::to_string(registry_.actDim()));
  requireMeta(store_, "segment_length", std::to_string(registry_.segmentLength()));
  // The pool path may move between runs; the latest one is what an export refers to.
  store_.setMeta("pool", registry_.path());
  for (const auto& [user, n] : store_.countsByUser()) {
    counts_.per_user[user] = n;
    counts_.stored_total += n;
  }
}

std::vector<Ack> Collector::ingest(const std::vector<CollectedLabel>& labels) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Ack> acks(labels.size());
  std::vector<CollectedLabel> valid;
  std::vector<std::size_t> valid_index;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    acks[i].label_id = labels[i].label_id;
    if (auto r = validateLabel(labels[i], registry_)) {
      acks[i].status = AckStatus::kRejected;
      acks[i].reason_code = r->code;
      acks[i].reason = r->message;
    } else {
      valid.push_back(labels[i]);
      valid_index.push_back(i);
    }
  }
  if (!valid.empty()) {
    const auto start = std::chrono::steady_clock::now();
    try {
      const std::vector<bool> stored = store_.commit(valid);
      for (std::size_t j = 0; j < valid.size(); ++j) {
        Ack& ack = acks[valid_index[j]];
        if (stored[j]) {
          ack.status = AckStatus::kStored;
          ++counts_.per_user[valid[j].user_id];
          ++counts_.stored_total;
          continue;
        }
        // An idempotency key replayed with another body is refused, not acked as a duplicate.
        const std::optional<CollectedLabel> kept = store_.find(valid[j].label_id);
        if (kept && sameContent(*kept, valid[j])) {
          ack.status = AckStatus::kDuplicate;
        } else {
          ack.status = AckStatus::kRejected;
          ack.reason_code = kConflictReason;
          ack.reason = msg("label_id '", valid[j].label_id, "': already stored with ",
                           kept ? describeContent(*kept) : "another body", "; this one has ",
                           describeContent(valid[j]));
        }
      }
      ++counts_.batches;
      counts_.last_commit_ok = true;
    } catch (const Error& e) {
      ++counts_.commit_failures;
      counts_.last_commit_ok = false;
      counts_.last_error = e.what();
      for (std::size_t idx : valid_index) {
        acks[idx].status = AckStatus::kRejected;
        acks[idx].reason_code = kStoreFailure;
        acks[idx].reason = msg("store: not stored, resend later: ", e.what());
      }
    }
    counts_.last_commit_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  for (const Ack& ack : acks) {
    if (ack.status == AckStatus::kDuplicate) ++counts_.duplicates_total;
    if (ack.status == AckStatus::kRejected) {
      ++counts_.rejected_total;
      ++counts_.rejects_by_reason[ack.reason_code];
    }
  }
  return acks;
}

CollectorCounts Collector::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

}  // namespace prec::data
