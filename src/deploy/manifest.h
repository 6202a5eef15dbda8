#pragma once
// The manifest of a policy bundle (docs/deploy.md): what was trained, from what, with which
// seeds, and per cluster which files serve it and how it fared at the validation gate. It is the
// signed part of a bundle; the files it names are bound to it by their sha256.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace prec::deploy {

inline constexpr int kManifestFormatVersion = 2;  // 2: clusters[].withheld

// A file inside the bundle directory: a plain name (no directories) and its content's hash.
struct BundleFileRef {
  std::string file;
  std::string sha256;  // lowercase hex; writeBundle fills it in
};

// One check of the validation gate. A value or threshold that is not a finite number (a metric
// that could not be computed) is written as JSON null and read back as NaN.
struct ValidationCheck {
  std::string name;
  double threshold = 0;
  double value = 0;
  bool passed = false;
  std::string detail;
};

struct ClusterValidation {
  bool passed = false;
  std::vector<ValidationCheck> checks;
};

struct ClusterManifest {
  int index = 0;
  std::vector<std::string> users;  // the user ids this cluster's policy serves
  bool empty = false;              // EM ended with no users in this cluster
  // Its users' policy failed the gate and is not in the bundle: they are assigned, not served.
  bool withheld = false;
  // Both present (the cluster is served), both absent (an empty cluster that was dropped), or
  // only the head (a withheld cluster: its head still assigns users).
  std::optional<BundleFileRef> policy;
  std::optional<BundleFileRef> head;  // the reward-head ensemble, for assigning new users
  ClusterValidation validation;

  bool served() const { return policy.has_value(); }
};

struct Manifest {
  int format_version = kManifestFormatVersion;
  std::string run_id;
  int k = 0;
  std::string env;
  std::string config_text;    // the effective (merged) config the run used
  std::string config_sha256;  // of config_text; writeBundle fills it in
  std::string pool_sha256;    // the trajectory pool file
  std::string labels_sha256;  // the label source (label file or store export)
  std::string code_version;
  std::map<std::string, std::uint64_t> seeds;  // stream name -> seed
  std::vector<ClusterManifest> clusters;       // exactly k, in index order
  // The frozen SPR encoder the heads read their features from: the policy server scores a new
  // user's labelled segments with it to assign them a cluster.
  BundleFileRef encoder;
  BundleFileRef report;  // the validation report
};

// The first thing wrong with a manifest: the field (a JSON path such as
// "clusters[1].validation.checks[0].passed") and why.
struct ManifestProblem {
  std::string field;
  std::string why;
};

// The exact text written to manifest.json (2-space indented JSON, final newline); the signature
// covers these bytes.
std::string manifestToJson(const Manifest& manifest);

// Reads a manifest, rejecting malformed JSON, a missing, unknown or mistyped field, and an
// inconsistent one (see checkManifest). Returns the problem instead of throwing.
std::optional<ManifestProblem> parseManifest(const std::string& json_text, Manifest* out);
// The same, throwing prec::Error "manifest: <field>: <why>".
Manifest manifestFromJson(const std::string& json_text);

// The rules a manifest's fields must satisfy together: a supported format version, k >= 1 and
// k clusters indexed 0..k-1, `empty` exactly when a cluster has no users, no user in two
// clusters, a non-empty cluster served unless withheld, a withheld cluster neither served nor
// validated, policy and head both present or both absent, file names
// plain and distinct, every sha256 64 lowercase hex characters.
std::optional<ManifestProblem> checkManifest(const Manifest& manifest);

// True for a name a bundle may hold: letters, digits, '.', '_', '-', not starting with '.', and
// not one of the bundle's own files (manifest.json, manifest.sig).
bool isPlainBundleFileName(const std::string& name);

}  // namespace prec::deploy
