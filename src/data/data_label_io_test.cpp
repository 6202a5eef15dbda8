#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "data/h5file.h"
#include "data/label_io.h"
#include "util/error.h"

namespace prec::data {
namespace {

std::string tmpPath(const std::string& name) {
  return ::testing::TempDir() + "/label_io_" + name + ".h5";
}

LabelSet smallSet() {
  LabelSet l;
  l.meta = {"hopper", "two_groups", 1, 42, "pools/hopper.h5", 50};
  l.user_ids = {"u0", "u1"};
  l.user = {0, 0, 1};
  l.segment = {5, 7, 5};
  l.value = {1.0f, 0.5f, 0.0f};
  l.weight = {1.0f, 1.0f, 0.0f};
  return l;
}

GroundTruth smallTruth() {
  GroundTruth g;
  g.w.resize(2, 3);
  g.w << 0.2, 0.3, 0.5, 1.0, 0.0, 0.0;
  g.clean_value = {1.0f, 1.0f, 0.0f};
  g.noise_type = {NoiseType::kNone, NoiseType::kEqual, NoiseType::kSkip};
  return g;
}

TEST(LabelIo, RoundTripKeepsEveryField) {
  const std::string path = tmpPath("roundtrip");
  saveLabels(path, smallSet(), smallTruth());
  const LabelSet l = loadLabels(path);
  EXPECT_EQ(l.meta.env, "hopper");
  EXPECT_EQ(l.meta.dist, "two_groups");
  EXPECT_EQ(l.meta.noise_level, 1);
  EXPECT_EQ(l.meta.seed, 42u);
  EXPECT_EQ(l.meta.pool, "pools/hopper.h5");
  EXPECT_EQ(l.meta.segment_length, 50);
  EXPECT_EQ(l.user_ids, smallSet().user_ids);
  EXPECT_EQ(l.user, smallSet().user);
  EXPECT_EQ(l.segment, smallSet().segment);
  EXPECT_EQ(l.value, smallSet().value);
  EXPECT_EQ(l.weight, smallSet().weight);
  const GroundTruth g = loadGroundTruth(path);
  EXPECT_EQ(g.w, smallTruth().w);
  EXPECT_EQ(g.clean_value, smallTruth().clean_value);
  EXPECT_EQ(g.noise_type, smallTruth().noise_type);
  EXPECT_TRUE(hasGroundTruth(path));
  std::remove(path.c_str());
}

TEST(LabelIo, FileWithoutTruthLoadsLabelsButNoTruth) {
  const std::string path = tmpPath("notruth");
  saveLabels(path, smallSet());
  EXPECT_EQ(loadLabels(path).size(), 3u);
  EXPECT_FALSE(hasGroundTruth(path));
  EXPECT_THROW(loadGroundTruth(path), Error);
  std::remove(path.c_str());
}

// loadLabels must never open ground_truth/: a corrupt ground-truth group cannot affect it.
TEST(LabelIo, LoadLabelsIgnoresCorruptGroundTruth) {
  const std::string path = tmpPath("corrupt_truth");
  saveLabels(path, smallSet());
  {
    H5File f = H5File::openReadWrite(path);
    f.writeStrings("ground_truth/w", {"not", "numbers"});
  }
  EXPECT_EQ(loadLabels(path).value, smallSet().value);
  EXPECT_THROW(loadGroundTruth(path), Error);
  std::remove(path.c_str());
}

TEST(LabelIo, BadValueNamesLabelAndValue) {
  LabelSet l = smallSet();
  l.value[2] = 0.7f;
  try {
    validate(l);
    FAIL() << "0.7 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("label 2: value 0.7"), std::string::npos) << e.what();
  }
}

TEST(LabelIo, RejectsUserOutOfRangeAndLengthMismatch) {
  LabelSet l = smallSet();
  l.user[1] = 2;
  EXPECT_THROW(validate(l), Error);
  l = smallSet();
  l.weight.pop_back();
  EXPECT_THROW(validate(l), Error);
}

TEST(LabelIo, RejectsWeightsOffTheSimplex) {
  GroundTruth g = smallTruth();
  g.w(1, 0) = 0.9;
  EXPECT_THROW(validate(g, smallSet()), Error);
}

TEST(LabelIo, ShortLabelArrayIsAnError) {
  const std::string path = tmpPath("short");
  {
    H5File f = H5File::create(path);
    f.setAttr("/", "env", "hopper");
    f.writeStrings("users/ids", {"u0"});
    f.write("labels/user", std::vector<std::int32_t>{0, 0, 0});
    f.write("labels/segment", std::vector<std::int64_t>{1, 2});  // one short
    f.write("labels/value", std::vector<float>{1, 0, 1});
    f.write("labels/weight", std::vector<float>{1, 1, 1});
  }
  EXPECT_THROW(loadLabels(path), Error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace prec::data
