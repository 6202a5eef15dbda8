// CSV and HDF5 export of the label store.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "data/label_export.h"
#include "data/label_io.h"
#include "data/label_test_support.h"
#include "util/error.h"

namespace prec::data {
namespace {

using testing::hopperSegment;
using testing::ScratchDir;
using testing::validLabel;

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void fill(LabelStore& store) {
  CollectedLabel inl = validLabel("inline-1", "carol", "", 0.5f);
  inl.has_segment = true;
  inl.segment = hopperSegment();
  store.commit({validLabel("q\"1", "bob", "4", 0.0f), validLabel("2", "alice", "0", 1.0f), inl,
                validLabel("3", "bob", "5", 0.5f)});
  store.setMeta("env", "hopper");
  store.setMeta("pool", "/pools/hopper.h5");
  store.setMeta("segment_length", "50");
}

TEST(LabelExport, CsvHasEveryLabel) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  fill(store);
  const auto summary = exportCsv(store, dir.file("out.csv"));
  EXPECT_EQ(summary.written, 4u);
  EXPECT_EQ(readAll(dir.file("out.csv")),
            "label_id,user_id,segment_id,value,stamp,has_segment\n"
            "\"q\"\"1\",\"bob\",\"4\",0,1.500000000,0\n"
            "\"2\",\"alice\",\"0\",1,1.500000000,0\n"
            "\"inline-1\",\"carol\",\"\",0.5,1.500000000,1\n"
            "\"3\",\"bob\",\"5\",0.5,1.500000000,0\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv.tmp")));
}

TEST(LabelExport, Hdf5IsALabelFileWithoutGroundTruth) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  fill(store);
  const auto summary = exportLabels(store, "hdf5", dir.file("out.h5"));
  EXPECT_EQ(summary.written, 3u);
  EXPECT_EQ(summary.skipped_inline, 1u);
  const LabelSet set = loadLabels(dir.file("out.h5"));
  EXPECT_EQ(set.user_ids, (std::vector<std::string>{"alice", "bob"}));
  EXPECT_EQ(set.user, (std::vector<std::int32_t>{1, 0, 1}));
  EXPECT_EQ(set.segment, (std::vector<std::int64_t>{4, 0, 5}));
  EXPECT_EQ(set.value, (std::vector<float>{0.0f, 1.0f, 0.5f}));
  EXPECT_EQ(set.weight, (std::vector<float>{1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(set.meta.env, "hopper");
  EXPECT_EQ(set.meta.pool, "/pools/hopper.h5");
  EXPECT_EQ(set.meta.segment_length, 50);
  EXPECT_FALSE(hasGroundTruth(dir.file("out.h5")));
}

TEST(LabelExport, UnknownFormatNamesIt) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  try {
    exportLabels(store, "xml", dir.file("out.xml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'xml'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.xml")));
}

TEST(LabelExport, UnwritablePathIsAnError) {
  ScratchDir dir;
  LabelStore store(dir.file("labels.db"));
  fill(store);
  EXPECT_THROW(exportCsv(store, dir.file("no/such/dir/out.csv")), Error);
  EXPECT_THROW(exportHdf5(store, dir.file("no/such/dir/out.h5")), Error);
}

}  // namespace
}  // namespace prec::data
