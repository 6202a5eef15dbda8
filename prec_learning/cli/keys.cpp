// `prec keys generate`: an Ed25519 signing key pair for policy bundles (src/deploy/signing.h).
#include <cstdio>

#include "command.h"
#include "deploy/signing.h"
#include "util/error.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec keys generate --out DIR [--force]\n"
    "  Writes DIR/prec_signing.key (the secret key, mode 0600: keep it to the deployer) and\n"
    "  DIR/prec_signing.pub (give it to whoever verifies bundles). Refuses to replace an\n"
    "  existing key unless --force.\n";

int generateCommand(const Flags& f) {
  const std::string out = f.require("out");
  const bool force = f.has("force");
  f.rejectUnknown();
  if (!f.positional().empty())
    throw Error(msg("prec keys generate: unexpected argument '", f.positional().front(), "'"));
  const deploy::KeyPairFiles files = deploy::generateKeyPair(out, force);
  const deploy::PublicKey key = deploy::loadPublicKey(files.public_key);
  std::printf("secret key  %s\npublic key  %s\nfingerprint %s\n", files.secret_key.c_str(),
              files.public_key.c_str(), key.fingerprint().c_str());
  return 0;
}

int runKeys(const std::vector<std::string>& args) {
  if (args.size() < 2) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  const std::string sub = args[1];
  const Flags f(args, 2);
  if (sub == "generate") return generateCommand(f);
  std::fprintf(stderr, "prec keys: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
  return 2;
}

const bool kRegistered = registerCommand(
    {"keys", "generate the Ed25519 key pair that signs policy bundles", &runKeys, kUsage});

}  // namespace
}  // namespace prec::cli
