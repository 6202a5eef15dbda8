#pragma once
// Subcommands of the `prec` tool. Each lives in cli/<name>.cpp and registers itself with
//   static const bool kRegistered = prec::cli::registerCommand({"pool", "summary", &runPool});
// The command receives the arguments after its name (argv[0] is the command name).
#include <map>
#include <set>
#include <string>
#include <vector>

namespace prec::cli {

using CommandFn = int (*)(const std::vector<std::string>& args);

struct Command {
  std::string name;
  std::string summary;
  CommandFn run;
  const char* usage = nullptr;  // printed for --help / -h; the summary when unset
};

bool registerCommand(const Command& command);
const std::map<std::string, Command>& commands();

// Flag parsing shared by all commands: "--key value", "--key=value" and "--flag".
class Flags {
 public:
  // `known` lists every flag the subcommand takes (without "--"). A flag outside it is an
  // error naming the flag, before the command does any work, so a typo (--transition for
  // --transitions) never runs with a default. Asking for a flag outside it is a bug, also
  // an error.
  Flags(const std::vector<std::string>& args, std::size_t first, std::set<std::string> known);
  // Without a list: every flag is accepted until rejectUnknown() (for commands that check
  // late; prefer the list).
  Flags(const std::vector<std::string>& args, std::size_t first = 1);
  bool has(const std::string& key) const;
  std::string get(const std::string& key, const std::string& fallback) const;
  std::string require(const std::string& key) const;  // throws prec::Error naming the flag
  long long getInt(const std::string& key, long long fallback) const;
  double getDouble(const std::string& key, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws prec::Error naming the first flag no get/has/require call asked for.
  void rejectUnknown() const;

 private:
  void ask(const std::string& key) const;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  std::set<std::string> known_;  // empty: not declared
  mutable std::set<std::string> asked_;
};

// The config folder of a command: --config-dir DIR when given, else ./config when it
// exists, else the installed <prefix>/share/prec/config. Data paths default to the project
// directory above it (data/pools/{env}.h5), so a checkout and an installation read alike.
std::string configDir(const Flags& f);

// "prec " + args as a shell would take them back: an argument holding anything outside
// [A-Za-z0-9_./,=:+-] is single-quoted. Tables carry it, so each says what made it.
std::string commandLine(const std::vector<std::string>& args);

// "a,b,,c" -> {"a", "b", "c"}: a flag's comma-separated list, empty items dropped.
std::vector<std::string> splitList(const std::string& text);
std::string projectDir(const std::string& config_dir);
// --<flag> FILE when given, else <configDir>/<name>.
std::string configFile(const Flags& f, const std::string& flag, const std::string& name);

}  // namespace prec::cli
