// sha256 of bytes and of files against the FIPS 180-2 test vectors; the streamed file hash
// equals the in-memory one across chunk boundaries.
#include <gtest/gtest.h>

#include "deploy/deploy_test_support.h"
#include "deploy/sha256.h"

namespace prec::deploy {
namespace {

using testing::DeployTest;

TEST(DeploySha256, MatchesPublishedVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_F(DeployTest, FileHashStreamsAcrossChunksAndEqualsTheBytesHash) {
  std::string bytes;
  for (int i = 0; i < 200001; ++i) bytes.push_back(static_cast<char>((i * 131) & 0xff));
  testing::writeAll(dir_ / "big.bin", bytes);
  EXPECT_EQ(sha256FileHex((dir_ / "big.bin").string()), sha256Hex(bytes));
  testing::writeAll(dir_ / "empty.bin", "");
  EXPECT_EQ(sha256FileHex((dir_ / "empty.bin").string()), sha256Hex(""));
}

TEST_F(DeployTest, MissingFileIsAnErrorNamingIt) {
  const std::string path = (dir_ / "nope.bin").string();
  const std::string e = testing::errorOf([&] { sha256FileHex(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
}

TEST(DeploySha256, RecognisesOnlyLowercaseHexOfTheRightLength) {
  const std::string h = sha256Hex("x");
  EXPECT_TRUE(isSha256Hex(h));
  std::string upper = h;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  EXPECT_FALSE(isSha256Hex(upper));
  EXPECT_FALSE(isSha256Hex(h.substr(1)));
  EXPECT_FALSE(isSha256Hex(h + "0"));
  EXPECT_FALSE(isSha256Hex(""));
}

}  // namespace
}  // namespace prec::deploy
