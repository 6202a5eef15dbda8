// Ed25519 key files and signatures: generation, the 0600 secret key, refusing to overwrite,
// sign/verify, and key-file errors that name the file and what is wrong.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "deploy/deploy_test_support.h"
#include "deploy/signing.h"

namespace prec::deploy {
namespace {

using testing::DeployTest;
namespace fs = std::filesystem;
using testing::errorOf;
using testing::readAll;
using testing::writeAll;

TEST_F(DeployTest, GeneratesAKeyPairWhoseSecretFileIsPrivate) {
  const KeyPairFiles files = generateKeyPair((dir_ / "keys").string());
  EXPECT_EQ(files.secret_key, (dir_ / "keys" / "prec_signing.key").string());
  EXPECT_EQ(files.public_key, (dir_ / "keys" / "prec_signing.pub").string());
  struct stat st {};
  ASSERT_EQ(::stat(files.secret_key.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(readAll(files.secret_key).rfind("prec-ed25519-secret-key ", 0), 0u);
  EXPECT_EQ(readAll(files.public_key).rfind("prec-ed25519-public-key ", 0), 0u);
  EXPECT_EQ(readAll(files.public_key).size(), std::string("prec-ed25519-public-key ").size() + 65);

  const SecretKey secret = loadSecretKey(files.secret_key);
  const PublicKey pub = loadPublicKey(files.public_key);
  EXPECT_EQ(secret.publicKey().bytes, pub.bytes);
  EXPECT_EQ(pub.origin, files.public_key);
  EXPECT_EQ(pub.fingerprint().size(), 16u);
}

TEST_F(DeployTest, RefusesToOverwriteAKeyUnlessAsked) {
  const KeyPairFiles first = generateKeyPair(dir_.string());
  const std::string before = readAll(first.public_key);
  const std::string e = errorOf([&] { generateKeyPair(dir_.string()); });
  EXPECT_NE(e.find("already exists"), std::string::npos) << e;
  EXPECT_EQ(readAll(first.public_key), before);
  generateKeyPair(dir_.string(), /*overwrite=*/true);
  EXPECT_NE(readAll(first.public_key), before);
}

TEST_F(DeployTest, SignaturesVerifyOnlyForTheSameMessageAndKey) {
  const KeyPairFiles a = generateKeyPair((dir_ / "a").string());
  const KeyPairFiles b = generateKeyPair((dir_ / "b").string());
  const SecretKey secret = loadSecretKey(a.secret_key);
  const Signature s = sign(secret, "manifest bytes");
  EXPECT_TRUE(verifySignature(loadPublicKey(a.public_key), "manifest bytes", s));
  EXPECT_FALSE(verifySignature(loadPublicKey(a.public_key), "manifest bytes ", s));
  EXPECT_FALSE(verifySignature(loadPublicKey(b.public_key), "manifest bytes", s));
  Signature flipped = s;
  flipped[10] ^= 0x01;
  EXPECT_FALSE(verifySignature(loadPublicKey(a.public_key), "manifest bytes", flipped));
}

TEST_F(DeployTest, SignatureFileIsReadStrictly) {
  const KeyPairFiles a = generateKeyPair(dir_.string());
  const Signature s = sign(loadSecretKey(a.secret_key), "m");
  const std::string text = signatureFileText(s);
  std::string why;
  ASSERT_TRUE(parseSignatureFile(text, &why).has_value()) << why;
  EXPECT_EQ(*parseSignatureFile(text, &why), s);
  EXPECT_FALSE(parseSignatureFile(text.substr(0, text.size() - 1), &why));  // no newline
  EXPECT_FALSE(parseSignatureFile(text + "\n", &why));
  std::string upper = text;
  for (std::size_t i = std::string("prec-ed25519-signature ").size(); i + 1 < upper.size(); ++i)
    upper[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(upper[i])));
  EXPECT_FALSE(parseSignatureFile(upper, &why));
  EXPECT_FALSE(parseSignatureFile("prec-ed25519-public-key " + text.substr(23), &why));
}

TEST_F(DeployTest, KeyFileErrorsNameTheFileAndTheProblem) {
  const KeyPairFiles keys = generateKeyPair(dir_.string());
  const std::string missing = (dir_ / "absent.key").string();
  std::string e = errorOf([&] { loadSecretKey(missing); });
  EXPECT_NE(e.find(missing), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;

  // A public key given where the secret key belongs (and the reverse).
  e = errorOf([&] { loadSecretKey(keys.public_key); });
  EXPECT_NE(e.find(keys.public_key), std::string::npos) << e;
  EXPECT_NE(e.find("wrong header"), std::string::npos) << e;
  e = errorOf([&] { loadPublicKey(keys.secret_key); });
  EXPECT_NE(e.find("wrong header"), std::string::npos) << e;

  const std::string pub = readAll(keys.public_key);
  const fs::path bad = dir_ / "bad.pub";
  writeAll(bad, pub.substr(0, pub.size() - 3) + "\n");
  e = errorOf([&] { loadPublicKey(bad.string()); });
  EXPECT_NE(e.find(bad.string()), std::string::npos) << e;
  EXPECT_NE(e.find("wrong length: 62"), std::string::npos) << e;

  std::string not_hex = pub;
  not_hex[30] = 'g';
  writeAll(bad, not_hex);
  e = errorOf([&] { loadPublicKey(bad.string()); });
  EXPECT_NE(e.find("not lowercase hex"), std::string::npos) << e;

  writeAll(bad, "");
  e = errorOf([&] { loadPublicKey(bad.string()); });
  EXPECT_NE(e.find("wrong header"), std::string::npos) << e;

  e = errorOf([&] { loadPublicKey(dir_.string()); });
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
}

}  // namespace
}  // namespace prec::deploy
