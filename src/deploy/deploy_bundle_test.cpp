// Signed bundles end to end: written, verified, and refused with the right reason for every kind
// of tampering (a flipped byte in any file, a hand-edited manifest re-hashed or re-signed by an
// untrusted key, a removed signature), for an honest but failed validation, and for a malformed
// manifest; writing is atomic and never produces an unsigned bundle.
#include <gtest/gtest.h>

#include <algorithm>

#include "deploy/deploy_test_support.h"
#include "deploy/sha256.h"

namespace prec::deploy {
namespace {

using testing::errorOf;
using testing::readAll;
using testing::writeAll;
namespace fs = std::filesystem;

class DeployBundle : public testing::DeployTest {
 protected:
  void SetUp() override {
    DeployTest::SetUp();
    keys_ = generateKeyPair((dir_ / "keys").string());
    other_ = generateKeyPair((dir_ / "other").string());
    trusted_ = {loadPublicKey(keys_.public_key)};
    bundle_ = (dir_ / "run-7" / "bundle").string();
  }

  Manifest write(const Manifest& m, const std::string& key_path = "") {
    return writeBundle(bundle_, m, testing::payloadsFor(m),
                       key_path.empty() ? keys_.secret_key : key_path);
  }

  BundleVerdict verify() const { return verifyBundle(bundle_, trusted_); }

  // Rewrites manifest.json from an edited manifest, leaving manifest.sig as it is.
  void replaceManifest(const Manifest& m) {
    writeAll(fs::path(bundle_) / "manifest.json", manifestToJson(m));
  }

  void resign(const std::string& key_path) {
    const std::string text = readAll(fs::path(bundle_) / "manifest.json");
    writeAll(fs::path(bundle_) / "manifest.sig",
             signatureFileText(sign(loadSecretKey(key_path), text)));
  }

  KeyPairFiles keys_, other_;
  std::vector<PublicKey> trusted_;
  std::string bundle_;
};

std::vector<std::string> checkNames(const BundleVerdict& v) {
  std::vector<std::string> names;
  for (const BundleCheck& c : v.checks) names.push_back(c.name);
  return names;
}

TEST_F(DeployBundle, RoundTripIsAcceptedWithEveryCheckListedInOrder) {
  const Manifest written = write(testing::sampleManifest());
  EXPECT_EQ(written.config_sha256, sha256Hex(written.config_text));
  EXPECT_EQ(written.clusters[0].policy->sha256,
            sha256FileHex(bundle_ + "/" + written.clusters[0].policy->file));

  const BundleVerdict v = verify();
  EXPECT_TRUE(v.accepted) << v.summary();
  EXPECT_EQ(v.reason, Refusal::kNone);
  EXPECT_NE(v.signed_by.find(keys_.public_key), std::string::npos) << v.signed_by;
  EXPECT_NE(v.signed_by.find(trusted_[0].fingerprint()), std::string::npos) << v.signed_by;
  EXPECT_EQ(
      checkNames(v),
      (std::vector<std::string>{
          "manifest present", "signature present", "signature valid", "manifest well-formed",
          "sha256 config.text", "sha256 policy_0.bin", "sha256 head_0.bin", "sha256 policy_1.bin",
          "sha256 head_1.bin", "sha256 encoder.bin", "sha256 validation_report.json",
          "cluster 0 validated", "cluster 1 validated", "cluster 2 dropped", "a cluster served"}));
  for (const BundleCheck& c : v.checks) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;

  const Manifest loaded = loadBundle(bundle_, trusted_);
  EXPECT_EQ(manifestToJson(loaded), manifestToJson(written));
  const std::vector<BundleFile> payloads = testing::payloadsFor(written);
  EXPECT_EQ(readBundleFile(bundle_, *loaded.clusters[1].head), payloads[3].contents);
  EXPECT_EQ(readAll(fs::path(bundle_) / "manifest.json"), manifestToJson(written));
}

TEST_F(DeployBundle, AWithheldClusterIsNotServedAndABundleServingNothingIsRefused) {
  // Cluster 1 failed the gate: withheld, its head but no policy in the bundle.
  Manifest m = testing::sampleManifest();
  m.clusters[1].withheld = true;
  m.clusters[1].policy.reset();
  m.clusters[1].validation.checks[0] = testing::check("return", 0.3, 0.1);
  m.clusters[1].validation.passed = false;
  write(m);
  BundleVerdict v = verify();
  EXPECT_TRUE(v.accepted) << v.summary();
  const std::vector<std::string> names = checkNames(v);
  EXPECT_NE(std::find(names.begin(), names.end(), "cluster 1 withheld"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "cluster 1 validated"), names.end());

  // Cluster 0 withheld too: nothing is left to serve.
  m.clusters[0].withheld = true;
  m.clusters[0].policy.reset();
  m.clusters[0].validation.checks[0] = testing::check("return", 0.3, 0.1);
  m.clusters[0].validation.passed = false;
  fs::remove_all(bundle_);
  write(m);
  v = verify();
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.reason, Refusal::kUnvalidated);
  EXPECT_EQ(v.failed_check, "served");
}

TEST_F(DeployBundle, AFlippedByteAnywhereInAnyFileIsRefusedWithTheRightReason) {
  write(testing::sampleManifest());
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(bundle_))
    files.push_back(entry.path().filename());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files, (std::vector<std::string>{"encoder.bin", "head_0.bin", "head_1.bin",
                                             "manifest.json", "manifest.sig", "policy_0.bin",
                                             "policy_1.bin", "validation_report.json"}));
  for (const std::string& name : files) {
    const fs::path path = fs::path(bundle_) / name;
    const std::string original = readAll(path);
    const bool signed_part = name == "manifest.json" || name == "manifest.sig";
    int refused = 0;
    for (std::size_t i = 0; i < original.size(); ++i) {
      for (const unsigned char bit : {0x01, 0x80}) {
        std::string bytes = original;
        bytes[i] = static_cast<char>(bytes[i] ^ bit);
        writeAll(path, bytes);
        const BundleVerdict v = verify();
        ASSERT_FALSE(v.accepted) << name << " byte " << i << " bit " << int(bit);
        if (signed_part) {
          ASSERT_EQ(v.reason, Refusal::kBadSignature)
              << name << " byte " << i << ": " << v.summary();
        } else {
          ASSERT_EQ(v.reason, Refusal::kHashMismatch) << name << " byte " << i;
          ASSERT_EQ(v.subject, name);
        }
        ++refused;
      }
    }
    writeAll(path, original);
    EXPECT_EQ(refused, static_cast<int>(2 * original.size())) << name;
  }
  EXPECT_TRUE(verify().accepted) << "restoring every byte restores the verdict";
}

TEST_F(DeployBundle, AChangedFileIsNamedAndAManifestRehashedByHandIsNotSigned) {
  const Manifest written = write(testing::sampleManifest());
  const fs::path policy = fs::path(bundle_) / "policy_1.bin";
  writeAll(policy, "a different policy");
  BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kHashMismatch);
  EXPECT_EQ(v.subject, "policy_1.bin");
  EXPECT_NE(v.summary().find("hash mismatch (policy_1.bin)"), std::string::npos) << v.summary();

  Manifest rehashed = written;
  rehashed.clusters[1].policy->sha256 = sha256FileHex(policy.string());
  replaceManifest(rehashed);
  v = verify();
  EXPECT_EQ(v.reason, Refusal::kBadSignature) << v.summary();

  resign(other_.secret_key);  // re-signed, but by a key nobody trusts
  EXPECT_EQ(verify().reason, Refusal::kBadSignature);
  resign(keys_.secret_key);  // the trusted key holder signs it: now it is their bundle
  EXPECT_TRUE(verify().accepted) << verify().summary();
}

TEST_F(DeployBundle, ABundleSignedByAnotherKeyIsRefusedUntilThatKeyIsTrusted) {
  write(testing::sampleManifest(), other_.secret_key);
  BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kBadSignature);
  EXPECT_NE(v.summary().find("none of the 1 trusted keys"), std::string::npos) << v.summary();
  const std::string e = errorOf([&] { loadBundle(bundle_, trusted_); });
  EXPECT_NE(e.find("refused: bad signature"), std::string::npos) << e;

  trusted_.push_back(loadPublicKey(other_.public_key));
  v = verify();
  EXPECT_TRUE(v.accepted) << v.summary();
  EXPECT_NE(v.signed_by.find(other_.public_key), std::string::npos) << v.signed_by;
}

TEST_F(DeployBundle, AnUnsignedBundleIsRefused) {
  write(testing::sampleManifest());
  fs::remove(fs::path(bundle_) / "manifest.sig");
  const BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kUnsigned);
  EXPECT_EQ(checkNames(v), (std::vector<std::string>{"manifest present", "signature present"}));
  const std::string e = errorOf([&] { loadBundle(bundle_, trusted_); });
  EXPECT_NE(e.find("refused: unsigned"), std::string::npos) << e;
}

TEST_F(DeployBundle, AFailedCheckIsRefusedAndPassedTrueSetByHandIsNotSigned) {
  Manifest m = testing::sampleManifest();
  m.clusters[1].validation.checks[0] = testing::check("return", 0.3, 0.1);
  m.clusters[1].validation.passed = false;
  const Manifest written = write(m);
  BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kUnvalidated);
  EXPECT_EQ(v.subject, "1");
  EXPECT_EQ(v.failed_check, "return");
  EXPECT_NE(v.summary().find("unvalidated (cluster 1, check return)"), std::string::npos)
      << v.summary();
  EXPECT_TRUE(v.checks[v.checks.size() - 4].passed);  // cluster 0 is still listed as fine

  Manifest forged = written;
  forged.clusters[1].validation.checks[0].passed = true;
  forged.clusters[1].validation.passed = true;
  replaceManifest(forged);  // its file hashes all still match
  EXPECT_EQ(verify().reason, Refusal::kBadSignature);
  resign(other_.secret_key);
  EXPECT_EQ(verify().reason, Refusal::kBadSignature);
  fs::remove(fs::path(bundle_) / "manifest.sig");
  EXPECT_EQ(verify().reason, Refusal::kUnsigned);
}

TEST_F(DeployBundle, AnOverallPassOverAFailedCheckOrNoChecksIsNotValidated) {
  Manifest m = testing::sampleManifest();
  m.clusters[0].validation.checks[1] = testing::check("welfare_gain", 0.0, -0.2);
  m.clusters[0].validation.passed = true;  // signed, but contradicted by its own check
  write(m);
  BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kUnvalidated);
  EXPECT_EQ(v.subject, "0");
  EXPECT_EQ(v.failed_check, "welfare_gain");

  m = testing::sampleManifest();
  m.clusters[1].validation.checks.clear();
  write(m);
  v = verify();
  EXPECT_EQ(v.reason, Refusal::kUnvalidated);
  EXPECT_EQ(v.subject, "1");
}

TEST_F(DeployBundle, ASignedButMalformedManifestNamesTheField) {
  write(testing::sampleManifest());
  std::string text = readAll(fs::path(bundle_) / "manifest.json");
  const std::string key = "\"run_id\"";
  text.replace(text.find(key), key.size(), "\"run_ID\"");
  writeAll(fs::path(bundle_) / "manifest.json", text);
  resign(keys_.secret_key);
  const BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kMalformed);
  EXPECT_EQ(v.subject, "run_id");
  EXPECT_NE(v.summary().find("malformed (run_id)"), std::string::npos) << v.summary();
}

TEST_F(DeployBundle, AMissingPayloadIsAHashMismatchNamingIt) {
  write(testing::sampleManifest());
  fs::remove(fs::path(bundle_) / "validation_report.json");
  const BundleVerdict v = verify();
  EXPECT_EQ(v.reason, Refusal::kHashMismatch);
  EXPECT_EQ(v.subject, "validation_report.json");
  EXPECT_NE(v.summary().find("missing"), std::string::npos) << v.summary();
}

TEST_F(DeployBundle, AKeptEmptyClusterIsValidatedLikeTheOthers) {
  Manifest m = testing::sampleManifest();
  m.clusters[2].policy = BundleFileRef{"policy_2.bin", ""};
  m.clusters[2].head = BundleFileRef{"head_2.bin", ""};
  write(m);
  BundleVerdict v = verify();  // kept, but no validation recorded
  EXPECT_EQ(v.reason, Refusal::kUnvalidated);
  EXPECT_EQ(v.subject, "2");

  m.clusters[2].validation.checks = {testing::check("return", 0.3, 0.4)};
  m.clusters[2].validation.passed = true;
  write(m);
  v = verify();
  EXPECT_TRUE(v.accepted) << v.summary();
  EXPECT_EQ(v.checks[v.checks.size() - 2].name, "cluster 2 validated");
}

TEST_F(DeployBundle, NoSigningKeyMeansNoBundle) {
  const std::string missing = (dir_ / "keys" / "absent.key").string();
  const Manifest m = testing::sampleManifest();
  const std::string e = errorOf([&] { write(m, missing); });
  EXPECT_NE(e.find(missing), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(bundle_));
  EXPECT_NE(errorOf([&] { write(m, keys_.public_key); }).find("wrong header"), std::string::npos);
  EXPECT_FALSE(fs::exists(bundle_));
}

TEST_F(DeployBundle, FilesMustMatchTheManifest) {
  const Manifest m = testing::sampleManifest();
  std::vector<BundleFile> files = testing::payloadsFor(m);
  files.pop_back();
  EXPECT_NE(errorOf([&] {
              writeBundle(bundle_, m, files, keys_.secret_key);
            }).find("validation_report.json: named by the manifest, not given"),
            std::string::npos);
  files = testing::payloadsFor(m);
  files.push_back(BundleFile::withContents("stray.bin", "x"));
  EXPECT_NE(errorOf([&] {
              writeBundle(bundle_, m, files, keys_.secret_key);
            }).find("stray.bin: not named by the manifest"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(bundle_));
}

TEST_F(DeployBundle, ReplacesABundleOnlyWithACompleteOne) {
  Manifest m = testing::sampleManifest();
  write(m);
  m.run_id = "run-7b";
  write(m);
  EXPECT_EQ(loadBundle(bundle_, trusted_).run_id, "run-7b");

  // A failing write (a source file that does not exist) leaves the previous bundle untouched.
  Manifest next = m;
  next.run_id = "run-7c";
  std::vector<BundleFile> files = testing::payloadsFor(next);
  files[0] = BundleFile::copyOf(files[0].name, (dir_ / "no-such-policy.bin").string());
  const std::string e = errorOf([&] { writeBundle(bundle_, next, files, keys_.secret_key); });
  EXPECT_NE(e.find("no-such-policy.bin"), std::string::npos) << e;
  EXPECT_EQ(loadBundle(bundle_, trusted_).run_id, "run-7b");

  // Copying from a file works, and no temporary sibling is left behind.
  writeAll(dir_ / "policy.src", "policy bytes");
  files[0] = BundleFile::copyOf(files[0].name, (dir_ / "policy.src").string());
  writeBundle(bundle_, next, files, keys_.secret_key);
  const Manifest loaded = loadBundle(bundle_, trusted_);
  EXPECT_EQ(loaded.run_id, "run-7c");
  EXPECT_EQ(readBundleFile(bundle_, *loaded.clusters[0].policy), "policy bytes");
  std::vector<std::string> siblings;
  for (const auto& entry : fs::directory_iterator(fs::path(bundle_).parent_path()))
    siblings.push_back(entry.path().filename());
  EXPECT_EQ(siblings, std::vector<std::string>{"bundle"});
}

TEST_F(DeployBundle, DoesNotReplaceADirectoryThatIsNotABundle) {
  fs::create_directories(bundle_);
  writeAll(fs::path(bundle_) / "notes.txt", "keep me");
  const std::string e = errorOf([&] { write(testing::sampleManifest()); });
  EXPECT_NE(e.find("not a bundle"), std::string::npos) << e;
  EXPECT_EQ(readAll(fs::path(bundle_) / "notes.txt"), "keep me");
}

TEST_F(DeployBundle, ReadingAFileChecksItsBytesAsRead) {
  const Manifest m = write(testing::sampleManifest());
  writeAll(fs::path(bundle_) / "head_0.bin", "swapped after verification");
  const std::string e = errorOf([&] { readBundleFile(bundle_, *m.clusters[0].head); });
  EXPECT_NE(e.find("hash mismatch"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] {
              readBundleFile(bundle_, BundleFileRef{"../keys/prec_signing.key", ""});
            }).find("not a plain file name"),
            std::string::npos);
}

TEST_F(DeployBundle, VerifyingNeedsADirectoryAndATrustedKey) {
  EXPECT_NE(
      errorOf([&] { verifyBundle((dir_ / "none").string(), trusted_); }).find("not a directory"),
      std::string::npos);
  write(testing::sampleManifest());
  EXPECT_NE(errorOf([&] { verifyBundle(bundle_, {}); }).find("no trusted public key"),
            std::string::npos);
}

}  // namespace
}  // namespace prec::deploy
