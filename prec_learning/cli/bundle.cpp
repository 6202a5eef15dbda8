// `prec bundle verify`: checks a policy bundle the way the policy server does (signature against
// the trusted keys, every file's sha256, every served cluster validated) and prints every check.
#include <cstdio>

#include "command.h"
#include "deploy/bundle.h"
#include "util/error.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec bundle verify DIR --public-key FILE [--public-key FILE2 ...]\n"
    "  Prints the result of every check and exits 0 only when the bundle is accepted\n"
    "  (1 when it is refused or cannot be read). Checks: docs/deploy.md.\n";

// Every value of a flag that may repeat. Flags keeps one value per flag, so the repeats are read
// here, by the same rules ("--key value" or "--key=value").
std::vector<std::string> repeatedFlag(const std::vector<std::string>& args, std::size_t first,
                                      const std::string& key) {
  std::vector<std::string> values;
  const std::string flag = "--" + key;
  for (std::size_t i = first; i < args.size(); ++i) {
    if (args[i].rfind(flag + "=", 0) == 0) {
      values.push_back(args[i].substr(flag.size() + 1));
    } else if (args[i] == flag) {
      if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0)
        throw Error(msg("flag ", flag, " needs a FILE"));
      values.push_back(args[++i]);
    }
  }
  return values;
}

int verifyCommand(const std::vector<std::string>& args) {
  const Flags f(args, 2);
  f.require("public-key");
  f.rejectUnknown();
  if (f.positional().size() != 1)
    throw Error(msg("prec bundle verify: expected one bundle directory, got ",
                    f.positional().size(), " arguments\n", kUsage));
  std::vector<deploy::PublicKey> keys;
  for (const std::string& path : repeatedFlag(args, 2, "public-key"))
    keys.push_back(deploy::loadPublicKey(path));
  const std::string dir = f.positional().front();
  const deploy::BundleVerdict verdict = deploy::verifyBundle(dir, keys);
  std::printf("bundle %s\n", dir.c_str());
  for (const deploy::BundleCheck& check : verdict.checks)
    std::printf("  %-4s %-30s %s\n", check.passed ? "ok" : "FAIL", check.name.c_str(),
                check.detail.c_str());
  std::printf("%s\n", verdict.summary().c_str());
  return verdict.accepted ? 0 : 1;
}

int runBundle(const std::vector<std::string>& args) {
  if (args.size() < 2) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  const std::string sub = args[1];
  if (sub == "verify") return verifyCommand(args);
  std::fprintf(stderr, "prec bundle: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

const bool kRegistered =
    registerCommand({"bundle", "verify a signed policy bundle (signature, hashes, validation)",
                     &runBundle, kUsage});

}  // namespace
}  // namespace prec::cli
