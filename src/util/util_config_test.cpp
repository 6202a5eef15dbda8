// The config loader: base merging, required keys, unknown keys and unread keys, each error
// naming the key and the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "util/config.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec {
namespace {

namespace fs = std::filesystem;

class UtilConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prec_util_cfg_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_ / "sub");
    std::ofstream(dir_ / "base.yaml")
        << "em: {nu: 0.05, iterations: 8}\ndata: {users: 30, hidden: [1, 2]}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(UtilConfig, OverridesBaseKeyByKeyAndRemembersWhereEachKeyCameFrom) {
  const std::string over = write("sub/over.yaml", "base: ../base.yaml\nem: {iterations: 2}\n");
  const Config c = Config::load(over);
  const ConfigSection em = c.section("em");
  EXPECT_EQ(em.get<int>("iterations"), 2);
  EXPECT_EQ(em.get<double>("nu"), 0.05);
  EXPECT_EQ(c.section("data").get<int>("users"), 30);
  EXPECT_EQ(em.origin("iterations"), over);
  EXPECT_NE(em.origin("nu").find("base.yaml"), std::string::npos);
  EXPECT_FALSE(c.hasSection("base"));
}

TEST_F(UtilConfig, AnOverrideOfAKeyTheBaseLacksIsAnErrorNamingKeyAndFile) {
  const std::string over = write("sub/typo.yaml", "base: ../base.yaml\nem: {iteratoins: 2}\n");
  const std::string e = errorOf([&] { Config::load(over); });
  EXPECT_NE(e.find("em.iteratoins"), std::string::npos) << e;
  EXPECT_NE(e.find("typo.yaml"), std::string::npos) << e;
  const std::string section = write("sub/sec.yaml", "base: ../base.yaml\nemm: {nu: 1}\n");
  EXPECT_NE(errorOf([&] { Config::load(section); }).find("'emm'"), std::string::npos);
}

TEST_F(UtilConfig, MissingKeyAndBadTypeNameTheKeyTheValueAndTheFile) {
  const Config c = Config::load((dir_ / "base.yaml").string());
  const std::string missing = errorOf([&] { c.section("em").get<int>("epochs"); });
  EXPECT_NE(missing.find("em.epochs: missing"), std::string::npos) << missing;
  EXPECT_NE(missing.find("base.yaml"), std::string::npos) << missing;
  const std::string bad = errorOf([&] { c.section("data").get<int>("hidden"); });
  EXPECT_NE(bad.find("data.hidden"), std::string::npos) << bad;
  EXPECT_NE(bad.find("[1, 2]"), std::string::npos) << bad;
  EXPECT_NE(bad.find("an integer"), std::string::npos) << bad;
  EXPECT_NE(errorOf([&] { c.section("iql"); }).find("'iql' is missing"), std::string::npos);
}

TEST_F(UtilConfig, RejectUnknownNamesTheFirstKeyNoLoaderAskedFor) {
  const Config c = Config::load((dir_ / "base.yaml").string());
  const ConfigSection em = c.section("em");
  em.get<double>("nu");
  const std::string e = errorOf([&] { em.rejectUnknown(); });
  EXPECT_NE(e.find("unknown key em.iterations"), std::string::npos) << e;
  em.get<int>("iterations");
  EXPECT_NO_THROW(em.rejectUnknown());
}

TEST_F(UtilConfig, UnreadKeysListsEveryLeafNothingRead) {
  const Config c = Config::load((dir_ / "base.yaml").string());
  c.section("em").get<double>("nu");
  c.section("data").get<std::vector<int>>("hidden");
  const auto unread = c.unreadKeys();
  ASSERT_EQ(unread.size(), 2u);
  EXPECT_EQ(unread[0].first, "em.iterations");
  EXPECT_EQ(unread[1].first, "data.users");
}

TEST_F(UtilConfig, OverlayAppliesInlineOverridesUnderTheSameRule) {
  Config c = Config::load((dir_ / "base.yaml").string());
  c.overlay(Config::parse("em: {nu: 0.2}", "goal.config_yaml"));
  EXPECT_EQ(c.section("em").get<double>("nu"), 0.2);
  EXPECT_EQ(c.section("em").origin("nu"), "goal.config_yaml");
  const std::string e =
      errorOf([&] { c.overlay(Config::parse("em: {nuu: 0.2}", "goal.config_yaml")); });
  EXPECT_NE(e.find("em.nuu"), std::string::npos) << e;
}

TEST_F(UtilConfig, MissingFileIsNamed) {
  const std::string e = errorOf([] { Config::load("/nonexistent/prec.yaml"); });
  EXPECT_NE(e.find("/nonexistent/prec.yaml"), std::string::npos) << e;
}

}  // namespace
}  // namespace prec
