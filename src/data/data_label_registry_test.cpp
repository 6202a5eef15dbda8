// The segment registry reads a pool file's segment count and root attrs.
#include <gtest/gtest.h>

#include "data/h5file.h"
#include "data/label_test_support.h"
#include "data/segment_registry.h"
#include "util/error.h"

namespace prec::data {
namespace {

using testing::fixturePath;
using testing::ScratchDir;

TEST(SegmentRegistry, ReadsTheFixturePool) {
  const auto reg = SegmentRegistry::fromPoolFile(fixturePath("tiny_pool_hopper.h5"));
  EXPECT_EQ(reg.env(), "hopper");
  EXPECT_EQ(reg.obsDim(), 11u);
  EXPECT_EQ(reg.actDim(), 3u);
  EXPECT_EQ(reg.segmentCount(), 6u);
  EXPECT_EQ(reg.segmentLength(), 50u);
  EXPECT_EQ(reg.row("5").value_or(99), 5u);
  EXPECT_FALSE(reg.row("6").has_value());
}

void writePool(const std::string& path, bool with_segments, std::int64_t obs_dim) {
  H5File f = H5File::create(path);
  f.setAttr("/", "env", "walker2d");
  f.setAttr("/", "obs_dim", obs_dim);
  f.setAttr("/", "act_dim", std::int64_t{6});
  f.setAttr("/", "segment_length", std::int64_t{50});
  if (with_segments) f.write<std::int64_t>("segments/start", {0, 50, 100}, 0);
}

TEST(SegmentRegistry, ReadsAPoolItDidNotWrite) {
  ScratchDir dir;
  writePool(dir.file("p.h5"), true, 17);
  const auto reg = SegmentRegistry::fromPoolFile(dir.file("p.h5"));
  EXPECT_EQ(reg.env(), "walker2d");
  EXPECT_EQ(reg.obsDim(), 17u);
  EXPECT_EQ(reg.actDim(), 6u);
  EXPECT_EQ(reg.segmentCount(), 3u);
  EXPECT_EQ(reg.path(), dir.file("p.h5"));
}

TEST(SegmentRegistry, MissingSegmentsIsAnErrorNamingTheKey) {
  ScratchDir dir;
  writePool(dir.file("p.h5"), false, 17);
  try {
    SegmentRegistry::fromPoolFile(dir.file("p.h5"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("segments/start"), std::string::npos) << e.what();
  }
}

TEST(SegmentRegistry, BadDimIsAnErrorNamingTheAttr) {
  ScratchDir dir;
  writePool(dir.file("p.h5"), true, 0);
  try {
    SegmentRegistry::fromPoolFile(dir.file("p.h5"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("obs_dim"), std::string::npos) << e.what();
  }
}

TEST(SegmentRegistry, MissingFileIsAnError) {
  EXPECT_THROW(SegmentRegistry::fromPoolFile("/nonexistent/pool.h5"), Error);
}

TEST(SegmentRegistry, OnlyCanonicalIds) {
  SegmentRegistry reg("hopper", 11, 3, 12, 50);
  EXPECT_EQ(reg.row("0").value_or(99), 0u);
  EXPECT_EQ(reg.row("11").value_or(99), 11u);
  for (const char* bad : {"12", "011", "00", "1.0", "1e1", " 1", "-0", ""}) {
    EXPECT_FALSE(reg.row(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace prec::data
