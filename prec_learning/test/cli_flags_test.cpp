// Flags, the parser every `prec` subcommand uses: values, defaults, typed errors, and the
// unknown-flag check that stops a mistyped flag from running with defaults.
#include <gtest/gtest.h>

#include "../cli/command.h"
#include "util/error.h"

namespace prec::cli {
namespace {

Flags parse(std::vector<std::string> args) {
  return Flags(args, 1);
}

TEST(CliFlags, ReadsValuesEqualsFormSwitchesAndPositionals) {
  // A flag followed by a non-flag takes it as its value, so the positional comes first.
  const Flags f = parse({"cmd", "file.h5", "--envs", "hopper", "--k=2,3", "--quiet"});
  EXPECT_EQ(f.get("envs", "all"), "hopper");
  EXPECT_EQ(f.get("k", ""), "2,3");
  EXPECT_TRUE(f.has("quiet"));
  EXPECT_EQ(f.get("seeds", "0"), "0");
  ASSERT_EQ(f.positional().size(), 1u);
  EXPECT_EQ(f.positional()[0], "file.h5");
}

TEST(CliFlags, BadNumbersAndMissingFlagsNameTheFlag) {
  const Flags f = parse({"cmd", "--noise", "two"});
  try {
    f.getInt("noise", 0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--noise"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("two"), std::string::npos) << e.what();
  }
  EXPECT_THROW(f.require("out"), Error);
}

TEST(CliFlags, RejectUnknownNamesAFlagNobodyAskedFor) {
  const Flags f = parse({"cmd", "--envs", "hopper", "--sedes", "1"});
  f.get("envs", "all");
  f.getInt("seeds", 0);
  try {
    f.rejectUnknown();
    FAIL() << "--sedes was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--sedes"), std::string::npos) << e.what();
  }
}

TEST(CliFlags, RejectUnknownAcceptsEveryFlagThatWasRead) {
  const Flags f = parse({"cmd", "--envs", "hopper", "--quiet"});
  f.get("envs", "all");
  f.has("quiet");
  EXPECT_NO_THROW(f.rejectUnknown());
}

}  // namespace
}  // namespace prec::cli
