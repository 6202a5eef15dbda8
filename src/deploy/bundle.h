#pragma once
// Policy bundles: a directory holding manifest.json, its detached Ed25519 signature manifest.sig,
// and the files the manifest names (per-cluster policy and reward-head files, the validation
// report), each bound to the manifest by its sha256. Layout and checks: docs/deploy.md.
//
// A hash alone proves only that the files match the manifest; the signature proves the manifest
// is the one the holder of the signing key wrote, and so that the served policies are the ones
// that passed validation.
#include <string>
#include <vector>

#include "deploy/manifest.h"
#include "deploy/signing.h"

namespace prec::deploy {

inline constexpr const char* kManifestFileName = "manifest.json";
inline constexpr const char* kSignatureFileName = "manifest.sig";

// A file to place in a bundle under `name` (the name the manifest refers to): either a copy of
// `source_path` or, when that is empty, `contents`.
struct BundleFile {
  std::string name;
  std::string source_path;
  std::string contents;

  static BundleFile copyOf(std::string name, std::string source_path);
  static BundleFile withContents(std::string name, std::string contents);
};

// Writes a signed bundle at `dir`. The files go into a temporary sibling directory; their sha256
// and the config's are filled into the manifest, which is checked (checkManifest), written and
// signed; then the directory is renamed into place, so `dir` holds either the previous complete
// bundle or the new one, never a mix. The signing key is loaded before anything is written: a
// missing or unreadable key is a prec::Error, never an unsigned bundle. `files` must hold
// exactly the files the manifest names. Returns the manifest as written.
Manifest writeBundle(const std::string& dir, const Manifest& manifest,
                     const std::vector<BundleFile>& files, const std::string& secret_key_path);

enum class Refusal {
  kNone,          // accepted
  kUnsigned,      // no manifest.sig
  kBadSignature,  // unreadable, or valid against none of the trusted keys
  kHashMismatch,  // subject: the file (or "config.text")
  kUnvalidated,   // subject: the cluster index; check: the failed check
  kMalformed,     // subject: the manifest field
};
const char* refusalName(Refusal refusal);  // "unsigned", "bad signature", ...

struct BundleCheck {
  std::string name;  // "signature present", "sha256 policy_0.bin", "cluster 1 validated", ...
  bool passed = false;
  std::string detail;
};

struct BundleVerdict {
  bool accepted = false;
  Refusal reason = Refusal::kNone;  // the first failed check's
  std::string subject;              // file, cluster index or field the reason is about
  std::string failed_check;         // kUnvalidated: the validation check that failed
  std::string signed_by;            // the trusted key that verified: "FILE (fingerprint F)"
  std::vector<BundleCheck> checks;  // in the order they ran

  // One line: "accepted (signed by ...)" or "refused: hash mismatch (policy_1.bin)".
  std::string summary() const;
};

// Checks, in order: manifest present; signature present; signature valid against one of the
// trusted keys; manifest well-formed; the config text against its sha256; every file's sha256
// (all files, each its own check); every served cluster validated (each its own check). After a
// failure among the first four nothing later can be trusted and checking stops. Throws
// prec::Error when `dir` is not a directory or no trusted key is given.
BundleVerdict verifyBundle(const std::string& dir, const std::vector<PublicKey>& trusted_keys);

// The verified manifest; throws prec::Error "bundle DIR refused: <summary>" otherwise.
Manifest loadBundle(const std::string& dir, const std::vector<PublicKey>& trusted_keys);

// Reads one file of a (verified) bundle and checks its bytes against the manifest's sha256 as
// they are read, so what the caller uses is what was checked. Throws prec::Error on a mismatch.
std::string readBundleFile(const std::string& dir, const BundleFileRef& ref);

}  // namespace prec::deploy
