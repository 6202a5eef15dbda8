#include <gtest/gtest.h>

#include "users/label_stream.h"
#include "util/error.h"

namespace prec::users {
namespace {

std::vector<StreamItem> items(int n) {
  std::vector<StreamItem> out;
  for (int i = 0; i < n; ++i) out.push_back({"l" + std::to_string(i), "u", i, 1.0f});
  return out;
}

TEST(UsersLabelStream, WindowLimitsLabelsInFlight) {
  LabelStream s(items(10), {0.0, 3, 1.0});
  EXPECT_EQ(s.due(0.0), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(s.due(0.1).empty());  // window full, nothing timed out
  EXPECT_TRUE(s.ack("l1", AckKind::kStored));
  EXPECT_EQ(s.due(0.2), (std::vector<std::size_t>{3}));
  EXPECT_EQ(s.counts().inFlight(), 3u);
}

TEST(UsersLabelStream, UnackedLabelsAreResentAfterTimeout) {
  LabelStream s(items(2), {0.0, 10, 1.0});
  EXPECT_EQ(s.due(0.0).size(), 2u);
  EXPECT_TRUE(s.ack("l0", AckKind::kStored));
  EXPECT_TRUE(s.due(0.5).empty());
  EXPECT_EQ(s.due(1.1), (std::vector<std::size_t>{1}));  // l1 was lost
  EXPECT_EQ(s.counts().resent, 1u);
  EXPECT_TRUE(s.ack("l1", AckKind::kDuplicate));  // the first copy had arrived after all
  EXPECT_TRUE(s.done());
  EXPECT_FALSE(s.ack("l1", AckKind::kStored));  // already settled
  EXPECT_FALSE(s.ack("other", AckKind::kStored));
  EXPECT_EQ(s.counts().stored, 1u);
  EXPECT_EQ(s.counts().duplicate, 1u);
}

TEST(UsersLabelStream, RetryIsDueImmediatelyRejectIsFinal) {
  LabelStream s(items(2), {0.0, 10, 5.0});
  s.due(0.0);
  EXPECT_TRUE(s.ack("l0", AckKind::kRetry));
  EXPECT_TRUE(s.ack("l1", AckKind::kRejected));
  EXPECT_EQ(s.due(0.01), (std::vector<std::size_t>{0}));
  EXPECT_FALSE(s.done());
  s.ack("l0", AckKind::kStored);
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.counts().rejected, 1u);
}

TEST(UsersLabelStream, RateCapsSendsPerSecond) {
  LabelStream s(items(100), {10.0, 1000, 100.0});
  std::size_t sent = 0;
  for (int k = 0; k <= 200; ++k) sent += s.due(k * 0.01).size();  // 2 s in 10 ms ticks
  EXPECT_GE(sent, 20u);
  EXPECT_LE(sent, 22u);  // 10/s for 2 s, plus the first token and one second's bucket at most
}

TEST(UsersLabelStream, ItemsFromLabelSetAndDuplicateIdsRejected) {
  data::LabelSet l;
  l.user_ids = {"a", "b"};
  l.user = {1, 0};
  l.segment = {4, 2};
  l.value = {0.5f, 1.0f};
  l.weight = {1.0f, 0.0f};
  const auto it = streamItems(l, "run");
  ASSERT_EQ(it.size(), 2u);
  EXPECT_EQ(it[0].label_id, "run-0");
  EXPECT_EQ(it[0].user_id, "b");
  EXPECT_EQ(it[0].segment, 4);
  EXPECT_EQ(it[0].value, 0.5f);
  std::vector<StreamItem> dup = {it[0], it[0]};
  EXPECT_THROW(LabelStream(dup, {}), Error);
  EXPECT_THROW(LabelStream(items(1), {0.0, 0, 1.0}), Error);
}

}  // namespace
}  // namespace prec::users
