#pragma once
// Ed25519 signing keys and detached signatures (libsodium crypto_sign_*).
//
// Key files are one line of text, so they can be read and copied by hand:
//   prec_signing.key  "prec-ed25519-secret-key <64 hex: the 32-byte Ed25519 seed>\n", mode 0600
//   prec_signing.pub  "prec-ed25519-public-key <64 hex: the 32-byte public key>\n"
// A signature file (manifest.sig) is likewise
//   "prec-ed25519-signature <128 hex: the 64-byte detached signature>\n"
// Key generation draws from the operating system's randomness (libsodium), deliberately not from
// a seeded stream: a reproducible signing key would be a public one.
#include <array>
#include <optional>
#include <string>

namespace prec::deploy {

inline constexpr std::size_t kPublicKeyBytes = 32;
inline constexpr std::size_t kSecretKeyBytes = 64;  // libsodium form: seed followed by public key
inline constexpr std::size_t kSignatureBytes = 64;
inline constexpr const char* kSecretKeyFileName = "prec_signing.key";
inline constexpr const char* kPublicKeyFileName = "prec_signing.pub";

struct PublicKey {
  std::array<unsigned char, kPublicKeyBytes> bytes{};
  std::string origin;  // the file it was read from, named in verdicts

  // First 16 hex characters of the key's sha256: short enough to compare by eye.
  std::string fingerprint() const;
};

// Wiped from memory when destroyed.
class SecretKey {
 public:
  SecretKey(const std::array<unsigned char, kSecretKeyBytes>& bytes, std::string origin);
  SecretKey(const SecretKey& other);
  SecretKey& operator=(const SecretKey& other);
  ~SecretKey();

  const std::array<unsigned char, kSecretKeyBytes>& bytes() const { return bytes_; }
  const std::string& origin() const { return origin_; }
  PublicKey publicKey() const;

 private:
  std::array<unsigned char, kSecretKeyBytes> bytes_;
  std::string origin_;
};

using Signature = std::array<unsigned char, kSignatureBytes>;

struct KeyPairFiles {
  std::string secret_key;  // DIR/prec_signing.key
  std::string public_key;  // DIR/prec_signing.pub
};

// Creates DIR when needed and writes a fresh key pair into it. Refuses (prec::Error naming the
// file) when either file exists, unless `overwrite`.
KeyPairFiles generateKeyPair(const std::string& dir, bool overwrite = false);

// Throw prec::Error naming the file and what is wrong: missing, unreadable, wrong header, wrong
// length, not lowercase hex.
SecretKey loadSecretKey(const std::string& path);
PublicKey loadPublicKey(const std::string& path);

Signature sign(const SecretKey& key, const std::string& message);
bool verifySignature(const PublicKey& key, const std::string& message, const Signature& signature);

// The exact text of a signature file, and its strict reading: nullopt (with `why`) for any text
// that is not exactly the header, one space, 128 lowercase hex characters and a newline.
std::string signatureFileText(const Signature& signature);
std::optional<Signature> parseSignatureFile(const std::string& text, std::string* why);

}  // namespace prec::deploy
