#include "data/collector.h"

#include <chrono>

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
        ack.status = stored[j] ? AckStatus::kStored : AckStatus::kDuplicate;
        if (stored[j]) {
          ++counts_.per_user[valid[j].user_id];
          ++counts_.stored_total;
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
