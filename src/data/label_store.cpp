#include "data/label_store.h"

#include <sqlite3.h>

#include <cstring>

#include "util/error.h"

namespace prec::data {
namespace {

// Bumped when the schema changes; a file with another version is refused, not migrated blindly.
constexpr int kSchemaVersion = 1;
constexpr int kBusyTimeoutMs = 5000;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS labels(
  seq INTEGER PRIMARY KEY,
  label_id TEXT NOT NULL UNIQUE,
  user_id TEXT NOT NULL,
  segment_id TEXT NOT NULL,
  value REAL NOT NULL,
  stamp REAL NOT NULL,
  seg_env TEXT,
  seg_length INTEGER,
  seg_state_dim INTEGER,
  seg_action_dim INTEGER,
  seg_states BLOB,
  seg_actions BLOB,
  seg_next_states BLOB);
CREATE INDEX IF NOT EXISTS labels_user ON labels(user_id);
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TRIGGER IF NOT EXISTS labels_no_update BEFORE UPDATE ON labels
  BEGIN SELECT RAISE(ABORT, 'stored labels are append-only'); END;
CREATE TRIGGER IF NOT EXISTS labels_no_delete BEFORE DELETE ON labels
  BEGIN SELECT RAISE(ABORT, 'stored labels are append-only'); END;
)sql";

constexpr const char* kInsert =
    "INSERT INTO labels(label_id, user_id, segment_id, value, stamp, seg_env, seg_length, "
    "seg_state_dim, seg_action_dim, seg_states, seg_actions, seg_next_states) "
    "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12) "
    "ON CONFLICT(label_id) DO NOTHING";

constexpr const char* kSelectAll =
    "SELECT label_id, user_id, segment_id, value, stamp, seg_env, seg_length, seg_state_dim, "
    "seg_action_dim, seg_states, seg_actions, seg_next_states FROM labels ORDER BY seq";
constexpr const char* kSelectOne =
    "SELECT label_id, user_id, segment_id, value, stamp, seg_env, seg_length, seg_state_dim, "
    "seg_action_dim, seg_states, seg_actions, seg_next_states FROM labels WHERE label_id = ?1";

// A prepared statement that finalizes itself.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& path, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      throw Error(msg("label store ", path, ": cannot prepare '", sql, "': ", sqlite3_errmsg(db)));
    }
  }
  ~Stmt() { sqlite3_finalize(stmt_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

std::string columnText(sqlite3_stmt* s, int col) {
  const unsigned char* text = sqlite3_column_text(s, col);
  return text ? std::string(reinterpret_cast<const char*>(text), sqlite3_column_bytes(s, col))
              : std::string();
}

std::vector<float> columnFloats(sqlite3_stmt* s, int col) {
  const void* blob = sqlite3_column_blob(s, col);
  const int bytes = sqlite3_column_bytes(s, col);
  std::vector<float> out(static_cast<std::size_t>(bytes) / sizeof(float));
  if (blob && !out.empty()) std::memcpy(out.data(), blob, out.size() * sizeof(float));
  return out;
}

int bindFloats(sqlite3_stmt* s, int col, const std::vector<float>& v) {
  // A zero-length blob, not NULL, so an empty next_states reads back as empty.
  return sqlite3_bind_blob(s, col, v.empty() ? "" : static_cast<const void*>(v.data()),
                           static_cast<int>(v.size() * sizeof(float)), SQLITE_TRANSIENT);
}

}  // namespace

LabelStore::LabelStore(const std::string& path, Open mode) : path_(path) {
  const bool read_only = mode == Open::kReadOnly;
  const int flags = (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) |
                    SQLITE_OPEN_FULLMUTEX | (mode == Open::kCreate ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(msg("label store ", path, ": cannot open: ", why));
  }
  try {
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    const std::string found = scalar("PRAGMA user_version");
    if (read_only) {  // a reader changes nothing: the writer made the schema
      if (found != std::to_string(kSchemaVersion))
        throw Error(msg("label store ", path, ": schema version ", found, " is not ", kSchemaVersion,
                        " (not a label store, or never opened by a collector)"));
      return;
    }
    if (found != "0" && found != std::to_string(kSchemaVersion)) {
      throw Error(
          msg("label store ", path, ": schema version ", found, " is not ", kSchemaVersion));
    }
    // WAL + FULL: each COMMIT fsyncs the WAL, so a returned commit is durable.
    if (scalar("PRAGMA journal_mode=WAL") != "wal") fail("cannot switch to WAL journal mode");
    exec("PRAGMA synchronous=FULL");
    exec(kSchema);
    exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
    if (sqlite3_prepare_v2(db_, kInsert, -1, &insert_, nullptr) != SQLITE_OK) {
      fail("cannot prepare insert");
    }
  } catch (...) {
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
    throw;
  }
}

LabelStore::~LabelStore() {
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

void LabelStore::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw Error(msg("label store ", path_, ": ", why, " (in: ", sql, ")"));
  }
}

std::string LabelStore::scalar(const char* sql) const {
  Stmt s(db_, path_, sql);
  if (sqlite3_step(s.get()) != SQLITE_ROW) fail(msg("no result from '", sql, "'"));
  return columnText(s.get(), 0);
}

void LabelStore::fail(const std::string& what) const {
  throw Error(msg("label store ", path_, ": ", what, ": ", sqlite3_errmsg(db_)));
}

std::vector<bool> LabelStore::commit(const std::vector<CollectedLabel>& labels) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!insert_) throw Error(msg("label store ", path_, ": opened read-only, cannot commit"));
  std::vector<bool> stored;
  stored.reserve(labels.size());
  exec("BEGIN IMMEDIATE");
  try {
    for (const CollectedLabel& l : labels) {
      sqlite3_reset(insert_);
      sqlite3_clear_bindings(insert_);
      int rc = sqlite3_bind_text(insert_, 1, l.label_id.data(), static_cast<int>(l.label_id.size()),
                                 SQLITE_STATIC);
      rc |= sqlite3_bind_text(insert_, 2, l.user_id.data(), static_cast<int>(l.user_id.size()),
                              SQLITE_STATIC);
      rc |= sqlite3_bind_text(insert_, 3, l.segment_id.data(),
                              static_cast<int>(l.segment_id.size()), SQLITE_STATIC);
      rc |= sqlite3_bind_double(insert_, 4, l.value);
      rc |= sqlite3_bind_double(insert_, 5, l.stamp);
      if (l.has_segment) {
        const InlineSegment& s = l.segment;
        rc |= sqlite3_bind_text(insert_, 6, s.env.data(), static_cast<int>(s.env.size()),
                                SQLITE_STATIC);
        rc |= sqlite3_bind_int64(insert_, 7, s.length);
        rc |= sqlite3_bind_int64(insert_, 8, s.state_dim);
        rc |= sqlite3_bind_int64(insert_, 9, s.action_dim);
        rc |= bindFloats(insert_, 10, s.states);
        rc |= bindFloats(insert_, 11, s.actions);
        rc |= bindFloats(insert_, 12, s.next_states);
      }
      if (rc != SQLITE_OK) fail(msg("cannot bind label '", l.label_id, "'"));
      if (sqlite3_step(insert_) != SQLITE_DONE) fail(msg("cannot insert label '", l.label_id, "'"));
      stored.push_back(sqlite3_changes(db_) == 1);
    }
    sqlite3_reset(insert_);
    exec("COMMIT");
  } catch (...) {
    sqlite3_reset(insert_);
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return stored;
}

bool LabelStore::contains(const std::string& label_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, "SELECT 1 FROM labels WHERE label_id = ?1");
  sqlite3_bind_text(s.get(), 1, label_id.data(), static_cast<int>(label_id.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s.get());
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail("cannot look up label");
  return rc == SQLITE_ROW;
}

std::uint64_t LabelStore::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, "SELECT COUNT(*) FROM labels");
  if (sqlite3_step(s.get()) != SQLITE_ROW) fail("cannot count labels");
  return static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 0));
}

std::vector<std::pair<std::string, std::uint64_t>> LabelStore::countsByUser() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, "SELECT user_id, COUNT(*) FROM labels GROUP BY user_id ORDER BY user_id");
  std::vector<std::pair<std::string, std::uint64_t>> out;
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    out.emplace_back(columnText(s.get(), 0),
                     static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 1)));
  }
  if (rc != SQLITE_DONE) fail("cannot count labels per user");
  return out;
}

namespace {
// One row of kSelectAll / kSelectOne.
CollectedLabel labelFromRow(sqlite3_stmt* row) {
  CollectedLabel l;
  l.label_id = columnText(row, 0);
  l.user_id = columnText(row, 1);
  l.segment_id = columnText(row, 2);
  l.value = static_cast<float>(sqlite3_column_double(row, 3));
  l.stamp = sqlite3_column_double(row, 4);
  l.has_segment = sqlite3_column_type(row, 5) != SQLITE_NULL;
  if (l.has_segment) {
    l.segment.env = columnText(row, 5);
    l.segment.length = static_cast<std::uint32_t>(sqlite3_column_int64(row, 6));
    l.segment.state_dim = static_cast<std::uint32_t>(sqlite3_column_int64(row, 7));
    l.segment.action_dim = static_cast<std::uint32_t>(sqlite3_column_int64(row, 8));
    l.segment.states = columnFloats(row, 9);
    l.segment.actions = columnFloats(row, 10);
    l.segment.next_states = columnFloats(row, 11);
  }
  return l;
}
}  // namespace

void LabelStore::forEach(const std::function<void(const CollectedLabel&)>& fn) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, kSelectAll);
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) fn(labelFromRow(s.get()));
  if (rc != SQLITE_DONE) fail("cannot read labels");
}

std::optional<CollectedLabel> LabelStore::find(const std::string& label_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, kSelectOne);
  sqlite3_bind_text(s.get(), 1, label_id.data(), static_cast<int>(label_id.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s.get());
  if (rc == SQLITE_ROW) return labelFromRow(s.get());
  if (rc != SQLITE_DONE) fail(msg("cannot look up label '", label_id, "'"));
  return std::nullopt;
}

std::optional<std::string> LabelStore::meta(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, "SELECT value FROM meta WHERE key = ?1");
  sqlite3_bind_text(s.get(), 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s.get());
  if (rc == SQLITE_ROW) return columnText(s.get(), 0);
  if (rc != SQLITE_DONE) fail(msg("cannot read meta '", key, "'"));
  return std::nullopt;
}

void LabelStore::setMeta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_,
         "INSERT INTO meta(key, value) VALUES(?1, ?2) "
         "ON CONFLICT(key) DO UPDATE SET value = excluded.value");
  sqlite3_bind_text(s.get(), 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  sqlite3_bind_text(s.get(), 2, value.data(), static_cast<int>(value.size()), SQLITE_STATIC);
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail(msg("cannot write meta '", key, "'"));
}

std::string LabelStore::integrityCheck() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, path_, "PRAGMA integrity_check");
  std::string out;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    if (!out.empty()) out += "; ";
    out += columnText(s.get(), 0);
  }
  return out;
}

}  // namespace prec::data
