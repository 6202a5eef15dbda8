// `prec`: the offline command-line tool (no roscore needed).
#include <cstdio>
#include <exception>

#include "command.h"
#include "util/error.h"

namespace prec::cli {

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> table;
  return table;
}

bool registerCommand(const Command& command) {
  registry()[command.name] = command;
  return true;
}

const std::map<std::string, Command>& commands() {
  return registry();
}

Flags::Flags(const std::vector<std::string>& args, std::size_t first) {
  for (std::size_t i = first; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0) {
      std::string key = a.substr(2);
      auto eq = key.find('=');
      if (eq != std::string::npos) {
        values_[key.substr(0, eq)] = key.substr(eq + 1);
      } else if (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) {
        values_[key] = args[++i];
      } else {
        values_[key] = "true";
      }
    } else {
      positional_.push_back(a);
    }
  }
}

bool Flags::has(const std::string& key) const {
  asked_.insert(key);
  return values_.count(key) > 0;
}

std::string Flags::get(const std::string& key, const std::string& fallback) const {
  asked_.insert(key);
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

std::string Flags::require(const std::string& key) const {
  asked_.insert(key);
  auto it = values_.find(key);
  if (it == values_.end()) throw Error(msg("missing required flag --", key));
  return it->second;
}

long long Flags::getInt(const std::string& key, long long fallback) const {
  if (!has(key)) return fallback;
  const std::string v = get(key, "");
  try {
    std::size_t used = 0;
    long long x = std::stoll(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw Error(msg("flag --", key, ": '", v, "' is not an integer"));
  }
}

double Flags::getDouble(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const std::string v = get(key, "");
  try {
    std::size_t used = 0;
    double x = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw Error(msg("flag --", key, ": '", v, "' is not a number"));
  }
}

void Flags::rejectUnknown() const {
  for (const auto& [key, value] : values_)
    if (!asked_.count(key)) throw Error(msg("unknown flag --", key, " (value '", value, "')"));
}

}  // namespace prec::cli

namespace {
bool asksForHelp(int argc, char** argv) {
  for (int i = 2; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return true;
  return false;
}

void usage() {
  std::fprintf(stderr, "usage: prec <command> [args]\n\ncommands:\n");
  for (const auto& [name, cmd] : prec::cli::commands())
    std::fprintf(stderr, "  %-10s %s\n", name.c_str(), cmd.summary.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const auto& table = prec::cli::commands();
  auto it = table.find(argv[1]);
  if (it == table.end()) {
    std::fprintf(stderr, "prec: unknown command '%s'\n", argv[1]);
    usage();
    return 2;
  }
  if (asksForHelp(argc, argv)) {
    const prec::cli::Command& cmd = it->second;
    std::fprintf(stderr, "%s", cmd.usage ? cmd.usage : (cmd.summary + "\n").c_str());
    return 0;
  }
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return it->second.run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prec %s: error: %s\n", argv[1], e.what());
    return 1;
  }
}
