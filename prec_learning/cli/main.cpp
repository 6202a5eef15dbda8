// `prec`: the offline command-line tool (no roscore needed).
#include <cstdio>
#include <exception>

#include "command.h"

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
