#include "deploy/sha256.h"

#include <sodium.h>

#include <fstream>
#include <vector>

#include "deploy/hex.h"
#include "deploy/sodium_init.h"
#include "util/error.h"

namespace prec::deploy {
namespace {

std::string finish(crypto_hash_sha256_state& state) {
  unsigned char digest[crypto_hash_sha256_BYTES];
  crypto_hash_sha256_final(&state, digest);
  return toHex(digest, sizeof digest);
}

}  // namespace

std::string sha256Hex(const std::string& bytes) {
  ensureSodium();
  crypto_hash_sha256_state state;
  crypto_hash_sha256_init(&state);
  crypto_hash_sha256_update(&state, reinterpret_cast<const unsigned char*>(bytes.data()),
                            bytes.size());
  return finish(state);
}

std::string sha256FileHex(const std::string& path) {
  ensureSodium();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(msg("sha256: cannot open file ", path));
  crypto_hash_sha256_state state;
  crypto_hash_sha256_init(&state);
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const std::streamsize got = in.gcount();
    if (got > 0)
      crypto_hash_sha256_update(&state, reinterpret_cast<const unsigned char*>(chunk.data()),
                                static_cast<unsigned long long>(got));
  }
  if (in.bad()) throw Error(msg("sha256: read error in file ", path));
  return finish(state);
}

bool isSha256Hex(const std::string& text) {
  return text.size() == 2 * crypto_hash_sha256_BYTES && fromHex(text).has_value();
}

}  // namespace prec::deploy
