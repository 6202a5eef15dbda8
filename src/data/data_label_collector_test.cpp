// The ROS-free collector: one ack per label in order, counts by user and by reject reason.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>

#include "data/collector.h"
#include "data/label_test_support.h"
#include "util/error.h"

namespace prec::data {
namespace {

using testing::ScratchDir;
using testing::tinyRegistry;
using testing::validLabel;

TEST(Collector, AcksEveryLabelInOrder) {
  ScratchDir dir;
  Collector c(dir.file("labels.db"), tinyRegistry());
  auto acks = c.ingest({validLabel("a", "u1"), validLabel("b", "bad user"),
                        validLabel("c", "u1", "3", 0.7f), validLabel("a", "u1"),
                        validLabel("d", "u2", "42"), validLabel("e", "u2")});
  ASSERT_EQ(acks.size(), 6u);
  const std::vector<AckStatus> want = {AckStatus::kStored,   AckStatus::kRejected,
                                       AckStatus::kRejected, AckStatus::kDuplicate,
                                       AckStatus::kRejected, AckStatus::kStored};
  const std::vector<std::string> codes = {"", "user_id", "value", "", "segment_id", ""};
  for (std::size_t i = 0; i < acks.size(); ++i) {
    EXPECT_EQ(acks[i].status, want[i]) << i;
    EXPECT_EQ(acks[i].reason_code, codes[i]) << i;
    EXPECT_EQ(acks[i].reason.empty(), codes[i].empty()) << i;
  }
  EXPECT_EQ(acks[2].reason, "value: 0.7 is not one of 0, 0.5, 1");
  EXPECT_EQ(acks[4].label_id, "d");

  const CollectorCounts n = c.counts();
  EXPECT_EQ(n.stored_total, 2u);
  EXPECT_EQ(n.duplicates_total, 1u);
  EXPECT_EQ(n.rejected_total, 3u);
  EXPECT_EQ(n.per_user.at("u1"), 1u);
  EXPECT_EQ(n.per_user.at("u2"), 1u);
  EXPECT_EQ(n.rejects_by_reason.at("user_id"), 1u);
  EXPECT_EQ(n.rejects_by_reason.at("value"), 1u);
  EXPECT_EQ(n.rejects_by_reason.at("segment_id"), 1u);
  EXPECT_EQ(c.store().count(), 2u);
}

TEST(Collector, RejectsDoNotTouchStoredLabels) {
  ScratchDir dir;
  Collector c(dir.file("labels.db"), tinyRegistry());
  c.ingest({validLabel("keep", "u1", "2", 0.0f)});
  // A rejected label with a stored id changes nothing.
  c.ingest({validLabel("keep", "u1", "2", NAN), validLabel("keep", "", "2", 1.0f)});
  std::vector<CollectedLabel> all;
  c.store().forEach([&](const CollectedLabel& l) { all.push_back(l); });
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].value, 0.0f);
}

// Another writer holds the database lock past the busy timeout (5 s): the commit fails, the
// valid labels are acked rejected with code "store", and a resend after the lock is gone works.
TEST(Collector, FailedCommitRejectsWithStoreCodeAndResendWorks) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  Collector c(db, tinyRegistry());
  c.ingest({validLabel("before")});
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  auto acks = c.ingest({validLabel("x"), validLabel("y", "bad user")});
  EXPECT_EQ(acks[0].status, AckStatus::kRejected);
  EXPECT_EQ(acks[0].reason_code, kStoreFailure);
  EXPECT_NE(acks[0].reason.find("resend"), std::string::npos) << acks[0].reason;
  EXPECT_EQ(acks[1].reason_code, "user_id");
  EXPECT_FALSE(c.counts().last_commit_ok);
  EXPECT_EQ(c.counts().commit_failures, 1u);
  EXPECT_EQ(c.counts().rejects_by_reason.at(kStoreFailure), 1u);
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  EXPECT_EQ(c.ingest({validLabel("x")})[0].status, AckStatus::kStored);
  EXPECT_TRUE(c.counts().last_commit_ok);
  EXPECT_EQ(c.store().count(), 2u);
  EXPECT_EQ(c.store().integrityCheck(), "ok");
}

TEST(Collector, CountsSurviveRestart) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  { Collector(db, tinyRegistry()).ingest({validLabel("a", "u1"), validLabel("b", "u2")}); }
  Collector c(db, tinyRegistry());
  EXPECT_EQ(c.counts().stored_total, 2u);
  EXPECT_EQ(c.counts().per_user.at("u2"), 1u);
  EXPECT_EQ(c.ingest({validLabel("a", "u1")})[0].status, AckStatus::kDuplicate);
}

TEST(Collector, RefusesAStoreOfAnotherEnv) {
  ScratchDir dir;
  const std::string db = dir.file("labels.db");
  { Collector(db, tinyRegistry()).ingest({validLabel("a")}); }
  try {
    Collector(db, SegmentRegistry("walker2d", 17, 6, 10, 50));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("walker2d"), std::string::npos) << e.what();
  }
}

// An idempotency key replayed with another body is a conflict: rejected naming both contents,
// the stored label untouched. The same body again (even stamped anew) is a duplicate.
TEST(Collector, ReplayWithOtherContentIsRejectedNamingBothValues) {
  ScratchDir dir;
  Collector c(dir.file("labels.db"), tinyRegistry());
  ASSERT_EQ(c.ingest({validLabel("a", "u1", "3", 1.0f)})[0].status, AckStatus::kStored);

  CollectedLabel again = validLabel("a", "u1", "3", 1.0f);
  again.stamp = 99.0;  // a resend is stamped anew: still the same label
  EXPECT_EQ(c.ingest({again})[0].status, AckStatus::kDuplicate);

  const Ack other_value = c.ingest({validLabel("a", "u1", "3", 0.0f)})[0];
  EXPECT_EQ(other_value.status, AckStatus::kRejected);
  EXPECT_EQ(other_value.reason_code, kConflictReason);
  EXPECT_NE(other_value.reason.find("label_id 'a'"), std::string::npos) << other_value.reason;
  EXPECT_NE(other_value.reason.find("stored with user_id 'u1', segment_id '3', value 1"),
            std::string::npos)
      << other_value.reason;
  EXPECT_NE(other_value.reason.find("this one has user_id 'u1', segment_id '3', value 0"),
            std::string::npos)
      << other_value.reason;
  EXPECT_EQ(c.ingest({validLabel("a", "u2", "3", 1.0f)})[0].status, AckStatus::kRejected);
  EXPECT_EQ(c.ingest({validLabel("a", "u1", "4", 1.0f)})[0].status, AckStatus::kRejected);

  // Within one batch: the first is stored, a second body under the same id is refused.
  const auto batch = c.ingest({validLabel("z", "u1", "3", 1.0f), validLabel("z", "u1", "3", 0.5f),
                               validLabel("z", "u1", "3", 1.0f)});
  EXPECT_EQ(batch[0].status, AckStatus::kStored);
  EXPECT_EQ(batch[1].status, AckStatus::kRejected);
  EXPECT_EQ(batch[2].status, AckStatus::kDuplicate);

  // Inline segments: other states under the same id conflict too.
  CollectedLabel inl = validLabel("s", "u1");
  inl.has_segment = true;
  inl.segment = testing::hopperSegment();
  ASSERT_EQ(c.ingest({inl})[0].status, AckStatus::kStored);
  EXPECT_EQ(c.ingest({inl})[0].status, AckStatus::kDuplicate);
  inl.segment.states[0] += 1.0f;
  EXPECT_EQ(c.ingest({inl})[0].status, AckStatus::kRejected);

  EXPECT_EQ(c.store().find("a")->value, 1.0f);
  EXPECT_EQ(c.store().count(), 3u);
  const CollectorCounts n = c.counts();
  EXPECT_EQ(n.stored_total, 3u);
  EXPECT_EQ(n.duplicates_total, 3u);
  EXPECT_EQ(n.rejects_by_reason.at(kConflictReason), 5u);
}

}  // namespace
}  // namespace prec::data
