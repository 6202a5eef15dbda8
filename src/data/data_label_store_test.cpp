// The SQLite label store: durability across reopen and SIGKILL, idempotency, append-only.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <set>

#include "data/label_store.h"
#include "data/label_test_support.h"
#include "util/error.h"

namespace prec::data {
namespace {

using testing::hopperSegment;
using testing::ScratchDir;
using testing::validLabel;

TEST(LabelStore, StoresAndReopens) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  {
    LabelStore store(db);
    auto stored = store.commit({validLabel("a", "u1"), validLabel("b", "u2", "0", 0.5f)});
    EXPECT_EQ(stored, (std::vector<bool>{true, true}));
  }
  LabelStore store(db);
  EXPECT_EQ(store.count(), 2u);
  EXPECT_TRUE(store.contains("a"));
  EXPECT_FALSE(store.contains("c"));
  const auto b = store.find("b");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->user_id, "u2");
  EXPECT_EQ(b->segment_id, "0");
  EXPECT_EQ(b->value, 0.5f);
  EXPECT_FALSE(store.find("c").has_value());
  std::vector<CollectedLabel> all;
  store.forEach([&](const CollectedLabel& l) { all.push_back(l); });
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].label_id, "b");
  EXPECT_EQ(all[1].user_id, "u2");
  EXPECT_EQ(all[1].segment_id, "0");
  EXPECT_EQ(all[1].value, 0.5f);
  EXPECT_EQ(all[1].stamp, 1.5);
  EXPECT_FALSE(all[1].has_segment);
  EXPECT_EQ(store.integrityCheck(), "ok");
}

TEST(LabelStore, UsesWalJournal) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  store.commit({validLabel("a")});
  EXPECT_TRUE(std::filesystem::exists(dir.file("labels.db-wal")));
}

TEST(LabelStore, IdempotentByLabelId) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  LabelStore store(db);
  EXPECT_EQ(store.commit({validLabel("a"), validLabel("b")}), (std::vector<bool>{true, true}));
  // A replay with other content keeps the first version; a repeat inside one batch counts once.
  auto again = store.commit(
      {validLabel("a", "mallory", "1", 0.0f), validLabel("c"), validLabel("c"), validLabel("b")});
  EXPECT_EQ(again, (std::vector<bool>{false, true, false, false}));
  EXPECT_EQ(store.count(), 3u);
  std::vector<CollectedLabel> all;
  store.forEach([&](const CollectedLabel& l) { all.push_back(l); });
  EXPECT_EQ(all[0].user_id, "alice");
  EXPECT_EQ(all[0].value, 1.0f);
  LabelStore reopened(db);
  EXPECT_EQ(reopened.commit({validLabel("a"), validLabel("c")}), (std::vector<bool>{false, false}));
  EXPECT_EQ(reopened.count(), 3u);
}

TEST(LabelStore, StoredRowsCannotBeUpdatedOrDeleted) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  LabelStore store(db);
  store.commit({validLabel("a"), validLabel("b")});
  // Even a second connection going around the class cannot remove or rewrite a label.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  EXPECT_NE(sqlite3_exec(raw, "DELETE FROM labels", nullptr, nullptr, nullptr), SQLITE_OK);
  EXPECT_NE(sqlite3_exec(raw, "UPDATE labels SET value = 0", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  EXPECT_EQ(store.count(), 2u);
  store.forEach([](const CollectedLabel& l) { EXPECT_EQ(l.value, 1.0f); });
}

TEST(LabelStore, InlineSegmentRoundTrips) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  CollectedLabel l = validLabel("x");
  l.has_segment = true;
  l.segment = hopperSegment(3);
  l.segment.states[5] = -7.25f;
  store.commit({l, validLabel("y")});
  std::vector<CollectedLabel> all;
  store.forEach([&](const CollectedLabel& c) { all.push_back(c); });
  ASSERT_EQ(all.size(), 2u);
  ASSERT_TRUE(all[0].has_segment);
  EXPECT_EQ(all[0].segment.env, "hopper");
  EXPECT_EQ(all[0].segment.length, 3u);
  EXPECT_EQ(all[0].segment.state_dim, 11u);
  EXPECT_EQ(all[0].segment.action_dim, 3u);
  EXPECT_EQ(all[0].segment.states, l.segment.states);
  EXPECT_EQ(all[0].segment.actions, l.segment.actions);
  EXPECT_TRUE(all[0].segment.next_states.empty());
  EXPECT_FALSE(all[1].has_segment);
}

TEST(LabelStore, CountsByUser) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  store.commit({validLabel("1", "bob"), validLabel("2", "alice"), validLabel("3", "bob")});
  using Row = std::pair<std::string, std::uint64_t>;
  EXPECT_EQ(store.countsByUser(), (std::vector<Row>{{"alice", 1}, {"bob", 2}}));
}

TEST(LabelStore, MetaIsKept) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  {
    LabelStore store(db);
    EXPECT_FALSE(store.meta("env").has_value());
    store.setMeta("env", "hopper");
  }
  EXPECT_EQ(LabelStore(db).meta("env").value_or(""), "hopper");
}

TEST(LabelStore, MustExistDoesNotCreate) {
  ScratchDir dir;
  EXPECT_THROW(LabelStore(dir.file("missing.db"), LabelStore::Open::kMustExist), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing.db")));
  { LabelStore created(dir.file("made.db")); }
  EXPECT_EQ(LabelStore(dir.file("made.db"), LabelStore::Open::kMustExist).count(), 0u);
}

TEST(LabelStore, AReaderSeesTheWritersCommitsAndCannotWrite) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  EXPECT_THROW(LabelStore(db, LabelStore::Open::kReadOnly), Error);  // missing
  EXPECT_FALSE(std::filesystem::exists(db));
  LabelStore writer(db);
  writer.commit({validLabel("a", "u1")});
  LabelStore reader(db, LabelStore::Open::kReadOnly);
  EXPECT_EQ(reader.count(), 1u);
  writer.commit({validLabel("b", "u2")});  // the writer keeps writing beside the reader
  EXPECT_EQ(reader.count(), 2u);
  EXPECT_THROW(reader.commit({validLabel("c", "u3")}), Error);
  EXPECT_EQ(writer.count(), 2u);
}

TEST(LabelStore, RefusesAFileThatIsNotADatabase) {
  ScratchDir dir;
  const std::string path = dir.file("junk.db");
  std::ofstream(path) << "this is not sqlite, just some text that is long enough to be a header";
  try {
    LabelStore store(path);
    FAIL() << "opened a text file as a store";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// A child commits batches and reports each committed batch on a pipe; it is SIGKILLed while
// still writing. Every batch it reported must be in the reopened store, whole.
TEST(LabelStore, SurvivesSigkillMidStream) {
  constexpr int kBatch = 20;
  constexpr int kAckedBeforeKill = 25;  // batches the parent waits for before the kill
  ScratchDir dir;
  const std::string db = dir.file("crash.db");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    try {
      LabelStore store(db);
      for (std::int32_t batch = 0;; ++batch) {
        std::vector<CollectedLabel> labels;
        for (int i = 0; i < kBatch; ++i) {
          labels.push_back(validLabel("b" + std::to_string(batch) + "-" + std::to_string(i),
                                      "u" + std::to_string(i % 3)));
        }
        store.commit(labels);
        // The ack goes out only after commit() returned, as the collector does.
        if (write(fds[1], &batch, sizeof(batch)) != sizeof(batch)) _exit(3);
      }
    } catch (...) {
      _exit(2);
    }
  }
  close(fds[1]);
  std::set<std::int32_t> acked;
  std::int32_t batch;
  while (static_cast<int>(acked.size()) < kAckedBeforeKill &&
         read(fds[0], &batch, sizeof(batch)) == sizeof(batch)) {
    acked.insert(batch);
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited early with status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  // Acks already in the pipe were sent before the kill: they count too.
  while (read(fds[0], &batch, sizeof(batch)) == sizeof(batch)) acked.insert(batch);
  close(fds[0]);
  ASSERT_GE(static_cast<int>(acked.size()), kAckedBeforeKill);

  LabelStore store(db);
  EXPECT_EQ(store.integrityCheck(), "ok");
  for (std::int32_t b : acked) {
    for (int i = 0; i < kBatch; ++i) {
      ASSERT_TRUE(store.contains("b" + std::to_string(b) + "-" + std::to_string(i)))
          << "acked batch " << b << " label " << i << " lost";
    }
  }
  // Batches are atomic: a batch cut by the kill is absent, never half there.
  EXPECT_EQ(store.count() % kBatch, 0u);
  EXPECT_GE(store.count(), acked.size() * kBatch);
  // The reopened store keeps accepting labels.
  EXPECT_EQ(store.commit({validLabel("after-crash")}), std::vector<bool>{true});
}

}  // namespace
}  // namespace prec::data
