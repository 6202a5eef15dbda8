#pragma once
// The collector's durable label store: one SQLite file in WAL mode with synchronous=FULL, so a
// commit that returned survives a crash or power loss. Idempotent by label_id (a second label
// with a stored id is not written; find() gives the stored one, so the caller can tell an
// identical replay from a conflicting one) and append-only: triggers refuse UPDATE and DELETE
// on stored labels, so nothing stored is ever lost.
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "data/collected_label.h"

struct sqlite3;
struct sqlite3_stmt;

namespace prec::data {

class LabelStore {
 public:
  // kReadOnly: a reader beside the collector (the learner): WAL lets it read while the
  // collector writes; commit() on it throws.
  enum class Open { kCreate, kMustExist, kReadOnly };
  // Opens (or, with kCreate, creates) the database. Throws prec::Error naming the path when it
  // is missing (kMustExist, kReadOnly), not a database of ours, or cannot be opened.
  explicit LabelStore(const std::string& path, Open mode = Open::kCreate);
  ~LabelStore();
  LabelStore(const LabelStore&) = delete;
  LabelStore& operator=(const LabelStore&) = delete;

  // Stores the labels in one durable transaction. Element i is true when label i was stored,
  // false when its label_id was already stored (earlier, or earlier in this batch). On failure
  // nothing of the batch is written and prec::Error is thrown. Labels must already be valid.
  std::vector<bool> commit(const std::vector<CollectedLabel>& labels);

  bool contains(const std::string& label_id) const;
  // The stored label with this id, if any.
  std::optional<CollectedLabel> find(const std::string& label_id) const;
  std::uint64_t count() const;
  // (user_id, stored labels), sorted by user_id.
  std::vector<std::pair<std::string, std::uint64_t>> countsByUser() const;
  // Every stored label in the order it was stored.
  void forEach(const std::function<void(const CollectedLabel&)>& fn) const;

  // Key/value facts about the store (env, pool path) written once by the collector.
  std::optional<std::string> meta(const std::string& key) const;
  void setMeta(const std::string& key, const std::string& value);

  // The result of PRAGMA integrity_check ("ok" when healthy).
  std::string integrityCheck() const;
  const std::string& path() const { return path_; }

 private:
  void exec(const char* sql) const;
  std::string scalar(const char* sql) const;              // first column of the first row
  [[noreturn]] void fail(const std::string& what) const;  // throws with sqlite's message

  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  mutable std::mutex mutex_;
};

}  // namespace prec::data
