#include "deploy/signing.h"

#include <sodium.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "deploy/hex.h"
#include "deploy/sha256.h"
#include "deploy/sodium_init.h"
#include "util/error.h"

namespace prec::deploy {
namespace {

namespace fs = std::filesystem;

static_assert(kPublicKeyBytes == crypto_sign_PUBLICKEYBYTES);
static_assert(kSecretKeyBytes == crypto_sign_SECRETKEYBYTES);
static_assert(kSignatureBytes == crypto_sign_BYTES);

constexpr const char* kSecretHeader = "prec-ed25519-secret-key";
constexpr const char* kPublicHeader = "prec-ed25519-public-key";
constexpr const char* kSignatureHeader = "prec-ed25519-signature";

std::string readKeyFile(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(msg(what, " file ", path, ": missing"));
  if (!fs::is_regular_file(path, ec))
    throw Error(msg(what, " file ", path, ": not a regular file"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw Error(msg(what, " file ", path, ": cannot be read"));
  if (text.str().size() > 4096)
    throw Error(msg(what, " file ", path, ": too large for a key file"));
  return text.str();
}

// "<header> <hex>" with an optional final newline; returns the decoded bytes.
std::vector<unsigned char> parseKeyText(const std::string& text, const std::string& header,
                                        std::size_t bytes, const std::string& path,
                                        const char* what) {
  std::string body = text;
  if (!body.empty() && body.back() == '\n') body.pop_back();
  const std::size_t space = body.find(' ');
  const std::string found = body.substr(0, std::min(space, std::size_t{40}));
  if (space == std::string::npos || body.compare(0, space, header) != 0)
    throw Error(
        msg(what, " file ", path, ": wrong header '", found, "' (expected '", header, "')"));
  const std::string hex = body.substr(space + 1);
  if (hex.size() != 2 * bytes)
    throw Error(msg(what, " file ", path, ": wrong length: ", hex.size(),
                    " hex characters, expected ", 2 * bytes));
  auto decoded = fromHex(hex);
  if (!decoded) throw Error(msg(what, " file ", path, ": key is not lowercase hex"));
  return *decoded;
}

void writeFileWithMode(const fs::path& path, const std::string& text, mode_t mode) {
  // Written under a temporary name with its final mode, so the key is never briefly readable.
  const fs::path tmp = path.string() + ".tmp";
  std::error_code ec;
  fs::remove(tmp, ec);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(msg("key file ", tmp.string(), ": cannot be created"));
    if (::chmod(tmp.c_str(), mode) != 0)
      throw Error(msg("key file ", tmp.string(), ": cannot set its mode"));
    out << text;
    out.flush();
    if (!out) throw Error(msg("key file ", tmp.string(), ": write failed"));
  }
  fs::rename(tmp, path, ec);
  if (ec) throw Error(msg("key file ", path.string(), ": cannot be written: ", ec.message()));
}

}  // namespace

std::string PublicKey::fingerprint() const {
  return sha256Hex(std::string(bytes.begin(), bytes.end())).substr(0, 16);
}

SecretKey::SecretKey(const std::array<unsigned char, kSecretKeyBytes>& bytes, std::string origin)
    : bytes_(bytes), origin_(std::move(origin)) {}
SecretKey::SecretKey(const SecretKey& other) = default;
SecretKey& SecretKey::operator=(const SecretKey& other) = default;
SecretKey::~SecretKey() {
  sodium_memzero(bytes_.data(), bytes_.size());
}

PublicKey SecretKey::publicKey() const {
  PublicKey key;
  crypto_sign_ed25519_sk_to_pk(key.bytes.data(), bytes_.data());
  key.origin = origin_;
  return key;
}

KeyPairFiles generateKeyPair(const std::string& dir, bool overwrite) {
  ensureSodium();
  const KeyPairFiles files{(fs::path(dir) / kSecretKeyFileName).string(),
                           (fs::path(dir) / kPublicKeyFileName).string()};
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(msg("key directory ", dir, ": cannot be created: ", ec.message()));
  if (!overwrite)
    for (const std::string& path : {files.secret_key, files.public_key})
      if (fs::exists(path))
        throw Error(msg("key file ", path, ": already exists (refusing to overwrite a key)"));
  std::array<unsigned char, kPublicKeyBytes> pk{};
  std::array<unsigned char, kSecretKeyBytes> sk{};
  crypto_sign_keypair(pk.data(), sk.data());
  std::array<unsigned char, crypto_sign_SEEDBYTES> seed{};
  crypto_sign_ed25519_sk_to_seed(seed.data(), sk.data());
  std::string secret_text =
      std::string(kSecretHeader) + " " + toHex(seed.data(), seed.size()) + "\n";
  sodium_memzero(sk.data(), sk.size());
  sodium_memzero(seed.data(), seed.size());
  writeFileWithMode(files.secret_key, secret_text, 0600);
  sodium_memzero(secret_text.data(), secret_text.size());
  writeFileWithMode(files.public_key,
                    std::string(kPublicHeader) + " " + toHex(pk.data(), pk.size()) + "\n", 0644);
  return files;
}

SecretKey loadSecretKey(const std::string& path) {
  ensureSodium();
  std::string text = readKeyFile(path, "secret key");
  std::vector<unsigned char> seed =
      parseKeyText(text, kSecretHeader, crypto_sign_SEEDBYTES, path, "secret key");
  sodium_memzero(text.data(), text.size());
  std::array<unsigned char, kPublicKeyBytes> pk{};
  std::array<unsigned char, kSecretKeyBytes> sk{};
  crypto_sign_seed_keypair(pk.data(), sk.data(), seed.data());
  sodium_memzero(seed.data(), seed.size());
  SecretKey key(sk, path);
  sodium_memzero(sk.data(), sk.size());
  return key;
}

PublicKey loadPublicKey(const std::string& path) {
  ensureSodium();
  const std::vector<unsigned char> bytes = parseKeyText(
      readKeyFile(path, "public key"), kPublicHeader, kPublicKeyBytes, path, "public key");
  PublicKey key;
  std::copy(bytes.begin(), bytes.end(), key.bytes.begin());
  key.origin = path;
  return key;
}

Signature sign(const SecretKey& key, const std::string& message) {
  ensureSodium();
  Signature signature{};
  crypto_sign_detached(signature.data(), nullptr,
                       reinterpret_cast<const unsigned char*>(message.data()), message.size(),
                       key.bytes().data());
  return signature;
}

bool verifySignature(const PublicKey& key, const std::string& message, const Signature& signature) {
  ensureSodium();
  return crypto_sign_verify_detached(signature.data(),
                                     reinterpret_cast<const unsigned char*>(message.data()),
                                     message.size(), key.bytes.data()) == 0;
}

std::string signatureFileText(const Signature& signature) {
  return std::string(kSignatureHeader) + " " + toHex(signature.data(), signature.size()) + "\n";
}

std::optional<Signature> parseSignatureFile(const std::string& text, std::string* why) {
  const std::string prefix = std::string(kSignatureHeader) + " ";
  auto fail = [&](const std::string& reason) -> std::optional<Signature> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (text.compare(0, prefix.size(), prefix) != 0)
    return fail(msg("does not start with '", prefix, "'"));
  if (text.size() != prefix.size() + 2 * kSignatureBytes + 1 || text.back() != '\n')
    return fail(
        msg("length ", text.size(), " bytes, expected ", prefix.size() + 2 * kSignatureBytes + 1));
  const auto bytes = fromHex(text.substr(prefix.size(), 2 * kSignatureBytes));
  if (!bytes) return fail("signature is not lowercase hex");
  Signature signature{};
  std::copy(bytes->begin(), bytes->end(), signature.begin());
  return signature;
}

}  // namespace prec::deploy
