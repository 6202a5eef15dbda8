// Flags, the parser every `prec` subcommand uses: values, defaults, typed errors, and the
// unknown-flag check that stops a mistyped flag from running with defaults; then the built
// `prec` itself, on every subcommand, with a mistyped flag.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "../cli/command.h"
#include "pipeline/run_dir.h"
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

TEST(CliFlags, DeclaredFlagsRejectAnUnknownOneAtOnce) {
  const std::vector<std::string> args = {"generate", "--env", "hopper", "--transition", "5000"};
  try {
    Flags(args, 1, {"env", "transitions"});
    FAIL() << "--transition was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown flag --transition "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--transitions"), std::string::npos) << e.what();
  }
  const Flags ok(args, 1, {"env", "transition"});
  EXPECT_EQ(ok.getInt("transition", 0), 5000);
  EXPECT_THROW(ok.get("seed", "0"), Error);  // read but not declared: a bug in the command
}

// Runs `prec ARGS` and returns (exit status, stderr + stdout).
std::pair<int, std::string> runPrec(const std::string& args) {
  const std::string cmd = std::string(PREC_CLI) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(CliFlags, SplitListDropsEmptyItems) {
  EXPECT_EQ(splitList("a,b,,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(splitList(",x,"), (std::vector<std::string>{"x"}));
  EXPECT_TRUE(splitList("").empty());
}

TEST(CliFlags, CommandLineQuotesOnlyWhatTheShellWouldSplit) {
  EXPECT_EQ(commandLine({"eval", "clustering", "--k", "2,3,5", "--out=results/x"}),
            "prec eval clustering --k 2,3,5 --out=results/x");
  EXPECT_EQ(commandLine({"--methods", "K-Means (Axis),PREC+", "", "it's"}),
            "prec --methods 'K-Means (Axis),PREC+' '' 'it'\\''s'");
}

TEST(CliFlags, EverySubcommandRejectsAMistypedFlagBeforeWorking) {
  // Each with the flags it requires, so only the typo is wrong.
  for (const char* sub :
       {"eval clustering", "pool generate --env hopper --out /nonexistent/x.h5",
        "pool import --format d4rl in.h5 --out x.h5", "pool describe x.h5",
        "pool probe --env hopper", "pool merge a.h5 b.h5 --out x.h5",
        "prior train --env hopper --out x.yaml", "prior eval x.yaml",
        "spr train --pool x.h5 --out x.bin", "users sample --pool x.h5 --out x.h5",
        "users sample-all --pools d --out d", "users noise-rates --pools d",
        "users describe --pool x.h5", "users calibrate --pool x.h5",
        "labels export --db x.db --format csv --out x.csv", "labels stats --db x.db"}) {
    const auto [status, out] = runPrec(std::string(sub) + " --transition 5000");
    EXPECT_EQ(status, 1) << sub << ": " << out;
    EXPECT_NE(out.find("unknown flag --transition "), std::string::npos) << sub << ": " << out;
  }
}

// One finished Random run of four users (two groups) under OUT; the read-back needs no pool.
void writeOneFinishedRun(const std::filesystem::path& out) {
  std::filesystem::create_directories(out / "runs/hopper/edge/seed0");
  std::ofstream(out / "runs/hopper/edge/seed0/random_k2.json")
      << R"({"env": "hopper", "dist": "edge", "seed": 0, "k": 2, "method": "Random",
             "sh": 0.25, "ch": 3.0, "defined": true, "non_empty": 2, "seconds": 0.1,
             "empty_clusters": null, "users": [{"w": [1, 0, 0]}, {"w": [0.9, 0.1, 0]},
             {"w": [0, 0, 1]}, {"w": [0, 0.1, 0.9]}]})";
}

// The table files name the command that wrote them: a call over some of OUT's runs
// replaces the tables, so they must say which runs they cover.
TEST(CliFlags, EvalClusteringTablesNameTheCommandThatMadeThem) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / "prec_cli_tables_test";
  fs::remove_all(out);
  writeOneFinishedRun(out);
  const std::string args =
      "eval clustering --envs hopper --dists edge --k 2 --seeds 0"
      " --methods Random --finished-only --config-dir " PREC_CONFIG_DIR " --out " +
      out.string();
  const auto [status, printed] = runPrec(args);
  ASSERT_EQ(status, 0) << printed;
  for (const char* name : {"table1.md", "per_env.md"}) {
    const std::string text = pipeline::readText(out / name);
    EXPECT_EQ(text.rfind("Made by `prec " + args + "`\n", 0), 0u) << name << ":\n" << text;
    EXPECT_NE(text.find("| Random | **0.250** |"), std::string::npos) << name << ":\n" << text;
  }
  fs::remove_all(out);
}

// A table over some of OUT's runs goes under its own name; the full tables stay as they were.
TEST(CliFlags, EvalClusteringTableSuffixNamesTheFilesItWrites) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / "prec_cli_table_suffix_test";
  fs::remove_all(out);
  writeOneFinishedRun(out);
  for (const char* name : {"table1.md", "per_env.md"}) std::ofstream(out / name) << "full table\n";
  const std::string args =
      "eval clustering --envs hopper --dists edge --k 2 --seeds 0 --methods Random"
      " --finished-only --table-suffix k2_seed-0 --config-dir " PREC_CONFIG_DIR " --out " +
      out.string();
  const auto [status, printed] = runPrec(args);
  ASSERT_EQ(status, 0) << printed;
  for (const char* name : {"table1_k2_seed-0.md", "per_env_k2_seed-0.md"}) {
    const std::string text = pipeline::readText(out / name);
    EXPECT_EQ(text.rfind("Made by `prec " + args + "`\n", 0), 0u) << name << ":\n" << text;
    EXPECT_NE(text.find("| Random | **0.250** |"), std::string::npos) << name << ":\n" << text;
  }
  EXPECT_EQ(pipeline::readText(out / "table1.md"), "full table\n");
  EXPECT_EQ(pipeline::readText(out / "per_env.md"), "full table\n");

  // A suffix that is no plain file-name part is refused by flag and value.
  const auto [bad_status, bad_out] = runPrec(
      "eval clustering --envs hopper --dists edge --k 2 --seeds 0 --methods Random"
      " --finished-only --table-suffix ../x --config-dir " PREC_CONFIG_DIR " --out " +
      out.string());
  EXPECT_EQ(bad_status, 1) << bad_out;
  EXPECT_NE(bad_out.find("flag --table-suffix: '../x'"), std::string::npos) << bad_out;
  fs::remove_all(out);
}

TEST(CliFlags, EverySubcommandHasHelp) {
  for (const char* cmd : {"eval", "pool", "prior", "spr", "users", "labels"}) {
    const auto [status, out] = runPrec(std::string(cmd) + " --help");
    EXPECT_EQ(status, 0) << cmd << ": " << out;
    EXPECT_NE(out.find("usage: prec " + std::string(cmd)), std::string::npos) << cmd << out;
  }
}

}  // namespace
}  // namespace prec::cli
