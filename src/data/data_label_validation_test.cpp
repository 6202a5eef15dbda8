// Every label validation rule (docs/collector.md), each with a passing and a failing case.
#include <gtest/gtest.h>

#include <limits>

#include "data/label_test_support.h"
#include "data/label_validation.h"

namespace prec::data {
namespace {

using testing::hopperSegment;
using testing::tinyRegistry;
using testing::validLabel;

std::string codeOf(const CollectedLabel& l) {
  auto r = validateLabel(l, tinyRegistry());
  return r ? r->code : "";
}

TEST(LabelValidation, ValidLabelPasses) {
  EXPECT_FALSE(validateLabel(validLabel("a"), tinyRegistry()).has_value());
}

TEST(LabelValidation, LabelIdMustBeNonEmpty) {
  EXPECT_EQ(codeOf(validLabel("")), "label_id");
  EXPECT_EQ(codeOf(validLabel(std::string(300, 'x'))), "label_id");
  EXPECT_EQ(codeOf(validLabel(std::string(256, 'x'))), "");
}

TEST(LabelValidation, UserIdLengthIsOneToSixtyFour) {
  EXPECT_FALSE(validateUserId(std::string(1, 'a')).has_value());
  EXPECT_FALSE(validateUserId(std::string(64, 'a')).has_value());
  EXPECT_EQ(validateUserId("")->code, "user_id");
  auto r = validateUserId(std::string(65, 'a'));
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->message.find("65 characters"), std::string::npos) << r->message;
}

TEST(LabelValidation, UserIdCharacterSet) {
  EXPECT_FALSE(validateUserId("Az09_.-").has_value());
  for (const char* bad : {"a b", "a/b", "a,b", "ü", "a\nb", "a;b", "a*"}) {
    auto r = validateUserId(bad);
    ASSERT_TRUE(r.has_value()) << bad;
    EXPECT_EQ(r->code, "user_id");
    EXPECT_NE(r->message.find("position"), std::string::npos) << r->message;
  }
}

TEST(LabelValidation, ValueIsZeroHalfOrOne) {
  for (float ok : {0.0f, 0.5f, 1.0f}) EXPECT_FALSE(validateValue(ok).has_value()) << ok;
  for (float bad : {0.7f, -1.0f, 2.0f, 0.49f, 1e-7f}) {
    auto r = validateValue(bad);
    ASSERT_TRUE(r.has_value()) << bad;
    EXPECT_EQ(r->code, "value");
  }
  EXPECT_EQ(validateValue(0.7f)->message, "value: 0.7 is not one of 0, 0.5, 1");
}

TEST(LabelValidation, ValueMustBeFinite) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    auto r = validateValue(bad);
    ASSERT_TRUE(r.has_value());
    EXPECT_NE(r->message.find("not finite"), std::string::npos) << r->message;
  }
}

TEST(LabelValidation, SegmentIdMustBeRegistered) {
  EXPECT_EQ(codeOf(validLabel("a", "u", "0")), "");
  EXPECT_EQ(codeOf(validLabel("a", "u", "5")), "");
  for (const char* bad : {"6", "-1", "", "03", "+3", "3 ", "abc", "99999999999999999999"}) {
    EXPECT_EQ(codeOf(validLabel("a", "u", bad)), "segment_id") << bad;
  }
  auto r = validateLabel(validLabel("a", "u", "6"), tinyRegistry());
  EXPECT_EQ(r->message,
            "segment_id: '6' is not in the registered pool (ids \"0\"..\"5\" of 6 segments)");
  auto empty = validateLabel(validLabel("a", "u", "0"), SegmentRegistry("hopper", 11, 3, 0, 50));
  ASSERT_TRUE(empty.has_value());
  EXPECT_NE(empty->message.find("has no segments"), std::string::npos) << empty->message;
}

TEST(LabelValidation, InlineSegmentReplacesSegmentId) {
  CollectedLabel l = validLabel("a", "u", "not-in-pool");
  l.has_segment = true;
  l.segment = hopperSegment();
  EXPECT_EQ(codeOf(l), "");
  l.segment.next_states.assign(4 * 11, 1.0f);
  EXPECT_EQ(codeOf(l), "");
}

TEST(LabelValidation, InlineSegmentMustMatchEnvAndDims) {
  CollectedLabel l = validLabel("a");
  l.has_segment = true;
  auto with = [&](auto edit) {
    CollectedLabel c = l;
    c.segment = hopperSegment();
    edit(c.segment);
    return codeOf(c);
  };
  EXPECT_EQ(with([](InlineSegment& s) { s.env = "walker2d"; }), "segment.env");
  EXPECT_EQ(with([](InlineSegment& s) { s.state_dim = 17; }), "segment.state_dim");
  EXPECT_EQ(with([](InlineSegment& s) { s.action_dim = 6; }), "segment.action_dim");
  EXPECT_EQ(with([](InlineSegment& s) { s.length = 0; }), "segment.length");
  EXPECT_EQ(with([](InlineSegment& s) { s.length = 1001; }), "segment.length");
  EXPECT_EQ(with([](InlineSegment& s) { s.states.pop_back(); }), "segment.states");
  EXPECT_EQ(with([](InlineSegment& s) { s.actions.push_back(0); }), "segment.actions");
  EXPECT_EQ(with([](InlineSegment& s) { s.next_states.assign(3, 0); }), "segment.next_states");
}

TEST(LabelValidation, InlineFloatsMustBeFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  CollectedLabel l = validLabel("a");
  l.has_segment = true;
  l.segment = hopperSegment();
  l.segment.states[17] = nan;
  auto r = validateLabel(l, tinyRegistry());
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->code, "segment.states");
  EXPECT_NE(r->message.find("segment.states[17] = nan"), std::string::npos) << r->message;
  l.segment = hopperSegment();
  l.segment.actions[2] = -inf;
  EXPECT_EQ(codeOf(l), "segment.actions");
  l.segment = hopperSegment();
  l.segment.next_states.assign(44, 0.0f);
  l.segment.next_states[43] = inf;
  EXPECT_EQ(codeOf(l), "segment.next_states");
}

}  // namespace
}  // namespace prec::data
