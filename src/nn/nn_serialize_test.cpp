// Save/load round trips and the errors for truncated, corrupt and mismatched files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "nn/ensemble.h"
#include "nn/mlp.h"
#include "util/error.h"

namespace prec::nn {
namespace {

std::string tempPath(const std::string& name) {
  return testing::TempDir() + "prec_nn_" + name + "_" + std::to_string(::getpid());
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}

std::string errorOf(const std::string& path) {
  try {
    Mlp::load(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const MlpConfig kConfig{{5, 8, 2}, 0.1};

TEST(NnSerialize, MlpRoundTripIsExact) {
  const std::string path = tempPath("mlp");
  Mlp net(kConfig, 3);
  net.save(path);
  Mlp back = Mlp::load(path);
  EXPECT_EQ(back.config().sizes, kConfig.sizes);
  EXPECT_EQ(back.config().dropout, kConfig.dropout);
  EXPECT_EQ(back.params(), net.params());
  const Matrix x = Matrix::Random(5, 4);
  EXPECT_EQ(Matrix(back.forward(x, false)), Matrix(net.forward(x, false)));
  std::remove(path.c_str());
}

TEST(NnSerialize, EnsembleRoundTripIsExact) {
  const std::string path = tempPath("ens");
  Ensemble ens(kConfig, 3, 4);
  ens.save(path);
  Ensemble back = Ensemble::load(path);
  ASSERT_EQ(back.size(), 3);
  for (int m = 0; m < 3; ++m) EXPECT_EQ(back.member(m).params(), ens.member(m).params());
  std::remove(path.c_str());
}

TEST(NnSerialize, TruncatedFileNamesFileAndProblem) {
  const std::string path = tempPath("trunc");
  Mlp(kConfig, 3).save(path);
  const std::string bytes = readAll(path);
  for (std::size_t keep :
       {std::size_t(0), std::size_t(10), std::size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    writeAll(path, bytes.substr(0, keep));
    const std::string e = errorOf(path);
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << "kept " << keep << ": " << e;
  }
  std::remove(path.c_str());
}

TEST(NnSerialize, CorruptByteIsACheckumMismatch) {
  const std::string path = tempPath("corrupt");
  Mlp(kConfig, 3).save(path);
  std::string bytes = readAll(path);
  bytes[bytes.size() / 2] ^= 0x20;  // one flipped bit inside the parameters
  writeAll(path, bytes);
  const std::string e = errorOf(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << e;
  std::remove(path.c_str());
}

TEST(NnSerialize, WrongMagicVersionAndKindAreNamed) {
  const std::string path = tempPath("kind");
  Ensemble(kConfig, 2, 1).save(path);
  EXPECT_NE(errorOf(path).find("holds a 'ensemble', expected a 'mlp'"), std::string::npos);
  std::string bytes = readAll(path);
  bytes[8] = 9;  // format version 9
  writeAll(path, bytes);
  EXPECT_NE(errorOf(path).find("format version 9 is not supported"), std::string::npos);
  writeAll(path, "hello world, this is not a network file");
  EXPECT_NE(errorOf(path).find("bad magic"), std::string::npos);
  std::remove(path.c_str());
  EXPECT_NE(errorOf(path).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace prec::nn
