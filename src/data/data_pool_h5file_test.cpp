#include "data/h5file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include "util/error.h"

namespace prec::data {
namespace {

std::string tempPath(const std::string& name) {
  return msg(::testing::TempDir(), "/prec_h5_", getpid(), "_", name);
}

// Asserts that `fn` throws prec::Error whose message contains every needle.
template <typename Fn>
void expectError(Fn fn, const std::vector<std::string>& needles) {
  try {
    fn();
    ADD_FAILURE() << "no exception; wanted one mentioning " << needles[0];
  } catch (const Error& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << " lacks " << n;
  }
}

TEST(H5File, RoundTripsEveryTypeAndAttributes) {
  std::string path = tempPath("roundtrip.h5");
  std::vector<float> f = {1.5f, -2.25f, 3, 4, 5, 6};
  std::vector<double> d = {0.1, 0.2, 0.3};
  std::vector<std::int32_t> i32 = {-7, 8};
  std::vector<std::int64_t> i64 = {1LL << 40, -3};
  std::vector<std::uint8_t> u8 = {0, 1, 255};
  {
    H5File h = H5File::create(path);
    h.write("a/b/floats", f, {2, 3});
    h.write("doubles", d, {3}, 0);  // contiguous, uncompressed
    h.write("ints/i32", i32);
    h.write("ints/i64", i64);
    h.write("u8", u8);
    h.write("empty", std::vector<float>{}, {0, 4});
    h.writeStrings("names", {"alpha", "", "ünïcode"});
    h.setAttr("/", "env", "hopper");
    h.setAttr("/", "seed", std::uint64_t{18446744073709551615ULL});
    h.setAttr("/", "obs_dim", std::int64_t{11});
    h.setAttr("a", "scale", 0.5);
  }
  H5File h = H5File::openRead(path);
  auto af = h.read<float>("a/b/floats", 2);
  EXPECT_EQ(af.values, f);
  EXPECT_EQ(af.rows(), 2u);
  EXPECT_EQ(af.cols(), 3u);
  EXPECT_EQ(h.read1d<double>("doubles", 3), d);
  EXPECT_EQ(h.read1d<std::int32_t>("ints/i32"), i32);
  EXPECT_EQ(h.read1d<std::int64_t>("ints/i64"), i64);
  EXPECT_EQ(h.read1d<std::uint8_t>("u8"), u8);
  auto empty = h.read<float>("empty", 2);
  EXPECT_TRUE(empty.values.empty());
  EXPECT_EQ(empty.cols(), 4u);
  EXPECT_EQ(h.readStrings("names"), (std::vector<std::string>{"alpha", "", "ünïcode"}));
  EXPECT_EQ(h.attrString("/", "env"), "hopper");
  EXPECT_EQ(h.attrUint("/", "seed"), 18446744073709551615ULL);
  EXPECT_EQ(h.attrInt("/", "obs_dim"), 11);
  EXPECT_DOUBLE_EQ(h.attrDouble("a", "scale"), 0.5);
  EXPECT_TRUE(h.exists("a/b/floats"));
  EXPECT_TRUE(h.isGroup("a/b"));
  EXPECT_FALSE(h.exists("a/c/floats"));
  EXPECT_FALSE(h.hasAttr("/", "nope"));
  EXPECT_EQ(h.children("ints"), (std::vector<std::string>{"i32", "i64"}));
  // Float widening and integer conversion are allowed within a type class.
  EXPECT_FLOAT_EQ(h.read1d<float>("doubles")[1], 0.2f);
  EXPECT_EQ(h.read1d<std::int64_t>("ints/i32")[0], -7);
  std::remove(path.c_str());
}

TEST(H5File, NamesFileAndKeyOnEveryMisuse) {
  std::string path = tempPath("misuse.h5");
  {
    H5File h = H5File::create(path);
    h.write("obs", std::vector<float>(6, 1.0f), {3, 2});
    h.write("len", std::vector<std::int64_t>{1, 2});
    expectError([&] { h.write("obs", std::vector<float>(6), {3, 2}); }, {"obs", "already exists"});
    expectError([&] { h.write("bad", std::vector<float>(5), {3, 2}); }, {"bad", "5 values"});
    expectError([&] { h.write("obs/inner", std::vector<float>(1)); }, {"obs", "not a group"});
  }
  H5File h = H5File::openRead(path);
  expectError([&] { h.read<float>("missing"); }, {path, "'missing'", "missing"});
  expectError([&] { h.read<float>("obs", 1); }, {path, "'obs'", "rank 2"});
  expectError([&] { h.read<std::int64_t>("obs"); }, {"'obs'", "not integer"});
  expectError([&] { h.read<float>("len"); }, {"'len'", "not floating-point"});
  expectError([&] { h.read1d<std::int64_t>("len", 3); }, {"'len'", "length 2, expected 3"});
  expectError([&] { h.readStrings("len"); }, {"'len'", "not a string"});
  expectError([&] { h.attrString("/", "env"); }, {path, "'env'", "missing"});
  std::remove(path.c_str());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

TEST(H5File, TruncatedOrCorruptFilesThrowInsteadOfCrashing) {
  std::string path = tempPath("full.h5");
  {
    H5File h = H5File::create(path);
    std::vector<float> big(20000);
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i % 97) * 0.37f;
    h.write("observations", big, {2000, 10});
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  // Cut at several points: inside the superblock, in the metadata, in the data.
  for (double frac : {0.01, 0.3, 0.6, 0.95}) {
    std::string cut = tempPath("cut.h5");
    writeBytes(cut, bytes.substr(0, static_cast<std::size_t>(bytes.size() * frac)));
    expectError(
        [&] {
          H5File h = H5File::openRead(cut);
          h.read<float>("observations", 2);
        },
        {cut});
    std::remove(cut.c_str());
  }
  std::string junk = tempPath("junk.h5");
  writeBytes(junk, std::string(4096, 'x'));
  expectError([&] { H5File::openRead(junk); }, {junk, "cannot open"});
  std::remove(junk.c_str());
  expectError([&] { H5File::openRead(tempPath("does_not_exist.h5")); }, {"does_not_exist"});
  std::remove(path.c_str());
}

}  // namespace
}  // namespace prec::data
