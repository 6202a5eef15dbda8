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

// Minimal flag parsing shared by all commands: "--key value" and "--flag" pairs.
class Flags {
 public:
  Flags(const std::vector<std::string>& args, std::size_t first = 1);
  bool has(const std::string& key) const;
  std::string get(const std::string& key, const std::string& fallback) const;
  std::string require(const std::string& key) const;  // throws prec::Error naming the flag
  long long getInt(const std::string& key, long long fallback) const;
  double getDouble(const std::string& key, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws prec::Error naming the first flag no get/has/require call asked for (a typo, or a
  // flag of another command), so a mistyped flag never silently runs with defaults.
  void rejectUnknown() const;

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  mutable std::set<std::string> asked_;
};

}  // namespace prec::cli
