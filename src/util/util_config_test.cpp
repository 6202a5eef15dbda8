// Config inheritance: `base:` files are merged key by key, relative to the including file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "util/config.h"
#include "util/error.h"

namespace prec {
namespace {

TEST(UtilConfig, MergedConfigOverridesBaseKeyByKey) {
  const auto dir = std::filesystem::temp_directory_path() / "prec_util_cfg_test";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "base.yaml") << "em: {nu: 0.05, iterations: 8}\ndata: {users: 30}\n";
  std::ofstream(dir / "sub" / "over.yaml") << "base: ../base.yaml\nem: {iterations: 2}\n";
  const YAML::Node c = loadMergedConfig((dir / "sub" / "over.yaml").string());
  EXPECT_EQ(c["em"]["iterations"].as<int>(), 2);
  EXPECT_EQ(c["em"]["nu"].as<double>(), 0.05);
  EXPECT_EQ(c["data"]["users"].as<int>(), 30);
  EXPECT_FALSE(c["base"]);
  std::filesystem::remove_all(dir);
}

TEST(UtilConfig, MissingFileIsNamed) {
  try {
    loadMergedConfig("/nonexistent/prec.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/prec.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prec
