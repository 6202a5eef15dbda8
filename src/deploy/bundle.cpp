#include "deploy/bundle.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "deploy/sha256.h"
#include "util/error.h"

namespace prec::deploy {
namespace {

namespace fs = std::filesystem;

// ---- writing ----

void fsyncPath(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw Error(msg("bundle: cannot open ", path.string(), " to sync it"));
  const int status = ::fsync(fd);
  ::close(fd);
  if (status != 0) throw Error(msg("bundle: fsync of ", path.string(), " failed"));
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw Error(msg("bundle: cannot write ", path.string()));
}

void placeFile(const BundleFile& file, const fs::path& dest) {
  if (file.source_path.empty()) {
    writeBytes(dest, file.contents);
    return;
  }
  std::error_code ec;
  if (!fs::is_regular_file(file.source_path, ec))
    throw Error(msg("bundle file ", file.name, ": source ", file.source_path,
                    " is missing or not a regular file"));
  fs::copy_file(file.source_path, dest, ec);
  if (ec)
    throw Error(
        msg("bundle file ", file.name, ": cannot copy ", file.source_path, ": ", ec.message()));
}

std::vector<BundleFileRef*> fileRefs(Manifest& m) {
  std::vector<BundleFileRef*> refs;
  for (ClusterManifest& c : m.clusters) {
    if (c.policy) refs.push_back(&*c.policy);
    if (c.head) refs.push_back(&*c.head);
  }
  refs.push_back(&m.encoder);
  refs.push_back(&m.report);
  return refs;
}

// Every file given is named by the manifest and every file the manifest names is given, once.
void checkFilesMatchManifest(Manifest& m, const std::vector<BundleFile>& files) {
  std::set<std::string> referenced;
  for (const BundleFileRef* ref : fileRefs(m)) referenced.insert(ref->file);
  std::set<std::string> given;
  for (const BundleFile& f : files) {
    if (!isPlainBundleFileName(f.name))
      throw Error(msg("bundle file '", f.name, "': not a plain file name"));
    if (!given.insert(f.name).second) throw Error(msg("bundle file ", f.name, ": given twice"));
    if (!referenced.count(f.name))
      throw Error(msg("bundle file ", f.name, ": not named by the manifest"));
  }
  for (const std::string& name : referenced)
    if (!given.count(name))
      throw Error(msg("bundle file ", name, ": named by the manifest, not given"));
}

bool looksLikeBundle(const fs::path& dir) {
  return fs::is_empty(dir) || fs::exists(dir / kManifestFileName);
}

// Puts the complete temporary directory at `target`. An existing bundle is swapped out in one
// atomic exchange (Linux renameat2), falling back to two renames where the file system lacks it.
void install(const fs::path& tmp, const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    fs::rename(tmp, target, ec);
    if (ec)
      throw Error(msg("bundle ", target.string(), ": cannot rename into place: ", ec.message()));
    return;
  }
  if (!fs::is_directory(target) || !looksLikeBundle(target))
    throw Error(msg("bundle ", target.string(),
                    ": exists and is not a bundle (no manifest.json); not replacing it"));
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(tmp, ec);  // now the previous bundle
    return;
  }
  const fs::path old = tmp.string() + ".old";
  fs::rename(target, old, ec);
  if (ec)
    throw Error(msg("bundle ", target.string(), ": cannot move the old bundle: ", ec.message()));
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code restore;
    fs::rename(old, target, restore);
    throw Error(msg("bundle ", target.string(), ": cannot rename into place: ", ec.message()));
  }
  fs::remove_all(old, ec);
}

fs::path makeTempSibling(const fs::path& target) {
  std::string pattern =
      (target.parent_path() / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw Error(msg("bundle ", target.string(),
                    ": cannot create a temporary directory beside it: ", std::strerror(errno)));
  return pattern;
}

// ---- verifying ----

enum class Read { kOk, kMissing, kNotRegular, kUnreadable };

Read readRegularFile(const fs::path& path, std::string* bytes) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (ec || !fs::exists(status)) return Read::kMissing;
  if (!fs::is_regular_file(status)) return Read::kNotRegular;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return Read::kUnreadable;
  *bytes = text.str();
  return Read::kOk;
}

const char* readProblem(Read r) {
  switch (r) {
    case Read::kMissing:
      return "missing";
    case Read::kNotRegular:
      return "not a regular file";
    case Read::kUnreadable:
      return "cannot be read";
    case Read::kOk:
      break;
  }
  return "";
}

class VerdictBuilder {
 public:
  bool check(const std::string& name, bool passed, const std::string& detail, Refusal reason,
             const std::string& subject, const std::string& failed_check = "") {
    verdict_.checks.push_back({name, passed, detail});
    if (!passed && verdict_.reason == Refusal::kNone) {
      verdict_.reason = reason;
      verdict_.subject = subject;
      verdict_.failed_check = failed_check;
    }
    return passed;
  }
  BundleVerdict& verdict() { return verdict_; }
  BundleVerdict finish() {
    verdict_.accepted = verdict_.reason == Refusal::kNone;
    return verdict_;
  }

 private:
  BundleVerdict verdict_;
};

// The served cluster's first failed check, or "" when it is validated. The overall flag is not
// trusted on its own: every check must pass, and there must be at least one.
std::string failedValidation(const ClusterManifest& c, std::string* detail) {
  if (c.validation.checks.empty()) {
    *detail = "no validation checks recorded";
    return "(none)";
  }
  for (const ValidationCheck& check : c.validation.checks)
    if (!check.passed) {
      *detail = msg(check.name, ": value ", check.value, " vs threshold ", check.threshold,
                    check.detail.empty() ? "" : " (" + check.detail + ")");
      return check.name;
    }
  if (!c.validation.passed) {
    *detail = "validation.passed is false although every check passed";
    return "validation.passed";
  }
  *detail = msg(c.validation.checks.size(), " checks passed");
  return "";
}

BundleVerdict verify(const std::string& dir, const std::vector<PublicKey>& trusted_keys,
                     Manifest* out) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(msg("bundle ", dir, ": not a directory"));
  if (trusted_keys.empty()) throw Error(msg("bundle ", dir, ": no trusted public key given"));
  VerdictBuilder v;
  const fs::path root(dir);

  std::string manifest_bytes;
  const Read manifest_read = readRegularFile(root / kManifestFileName, &manifest_bytes);
  if (!v.check("manifest present", manifest_read == Read::kOk,
               manifest_read == Read::kOk ? kManifestFileName
                                          : msg(kManifestFileName, " ", readProblem(manifest_read)),
               Refusal::kMalformed, kManifestFileName))
    return v.finish();

  std::string signature_text;
  const Read signature_read = readRegularFile(root / kSignatureFileName, &signature_text);
  if (!v.check("signature present", signature_read == Read::kOk,
               signature_read == Read::kOk
                   ? kSignatureFileName
                   : msg(kSignatureFileName, " ", readProblem(signature_read)),
               Refusal::kUnsigned, kSignatureFileName))
    return v.finish();

  std::string why;
  const auto signature = parseSignatureFile(signature_text, &why);
  if (!signature) {
    v.check("signature valid", false, msg(kSignatureFileName, " unreadable: ", why),
            Refusal::kBadSignature, kSignatureFileName);
    return v.finish();
  }
  const PublicKey* signer = nullptr;
  for (const PublicKey& key : trusted_keys)
    if (verifySignature(key, manifest_bytes, *signature)) {
      signer = &key;
      break;
    }
  if (signer)
    v.verdict().signed_by = msg(signer->origin, " (fingerprint ", signer->fingerprint(), ")");
  if (!v.check("signature valid", signer != nullptr,
               signer ? "by " + v.verdict().signed_by
                      : msg("valid against none of the ", trusted_keys.size(), " trusted keys"),
               Refusal::kBadSignature, kSignatureFileName))
    return v.finish();

  Manifest m;
  const auto problem = parseManifest(manifest_bytes, &m);
  if (!v.check("manifest well-formed", !problem,
               problem ? problem->field + ": " + problem->why : msg("run ", m.run_id, ", k ", m.k),
               Refusal::kMalformed, problem ? problem->field : ""))
    return v.finish();

  const std::string config_hash = sha256Hex(m.config_text);
  v.check("sha256 config.text", config_hash == m.config_sha256,
          config_hash == m.config_sha256 ? "matches" : "is " + config_hash, Refusal::kHashMismatch,
          "config.text");

  for (const BundleFileRef* ref : fileRefs(m)) {
    std::string detail = "matches";
    bool ok = false;
    std::error_code fec;
    const fs::file_status status = fs::symlink_status(root / ref->file, fec);
    if (fec || !fs::exists(status))
      detail = "missing";
    else if (!fs::is_regular_file(status))
      detail = "not a regular file";
    else {
      const std::string actual = sha256FileHex((root / ref->file).string());
      ok = actual == ref->sha256;
      if (!ok) detail = "is " + actual + ", manifest says " + ref->sha256;
    }
    v.check("sha256 " + ref->file, ok, detail, Refusal::kHashMismatch, ref->file);
  }

  int served = 0;
  for (const ClusterManifest& c : m.clusters) {
    const std::string name = msg("cluster ", c.index);
    if (c.withheld) {
      std::string detail;
      failedValidation(c, &detail);
      v.check(name + " withheld", true,
              msg(c.users.size(), " users, no policy: not served (failed ", detail, ")"),
              Refusal::kNone, "");
      continue;
    }
    if (!c.served()) {
      v.check(name + " dropped", true, "empty, no policy: not served", Refusal::kNone, "");
      continue;
    }
    ++served;
    std::string detail;
    const std::string failed = failedValidation(c, &detail);
    v.check(name + " validated", failed.empty(), detail, Refusal::kUnvalidated, msg(c.index),
            failed);
  }
  v.check("a cluster served", served > 0,
          served > 0 ? msg(served, " of ", m.clusters.size(), " clusters served")
                     : "every cluster is withheld or dropped: nothing to serve",
          Refusal::kUnvalidated, "", "served");
  if (out) *out = std::move(m);
  return v.finish();
}

}  // namespace

BundleFile BundleFile::copyOf(std::string name, std::string source_path) {
  return BundleFile{std::move(name), std::move(source_path), ""};
}

BundleFile BundleFile::withContents(std::string name, std::string contents) {
  return BundleFile{std::move(name), "", std::move(contents)};
}

Manifest writeBundle(const std::string& dir, const Manifest& manifest,
                     const std::vector<BundleFile>& files, const std::string& secret_key_path) {
  const SecretKey key = loadSecretKey(secret_key_path);  // before anything is written
  Manifest m = manifest;
  checkFilesMatchManifest(m, files);

  fs::path target = fs::absolute(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "runs/x/bundle/"
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw Error(msg("bundle ", dir, ": cannot create its parent: ", ec.message()));
  const fs::path tmp = makeTempSibling(target);
  try {
    std::map<std::string, std::string> hashes;
    for (const BundleFile& f : files) {
      placeFile(f, tmp / f.name);
      fsyncPath(tmp / f.name);
      hashes[f.name] = sha256FileHex((tmp / f.name).string());  // the bytes in the bundle
    }
    for (BundleFileRef* ref : fileRefs(m)) ref->sha256 = hashes.at(ref->file);
    m.config_sha256 = sha256Hex(m.config_text);
    if (auto problem = checkManifest(m))
      throw Error(msg("bundle ", dir, ": manifest ", problem->field, ": ", problem->why));
    const std::string text = manifestToJson(m);
    writeBytes(tmp / kManifestFileName, text);
    writeBytes(tmp / kSignatureFileName, signatureFileText(sign(key, text)));
    fsyncPath(tmp / kManifestFileName);
    fsyncPath(tmp / kSignatureFileName);
    fsyncPath(tmp);
    install(tmp, target);
    fsyncPath(target.parent_path());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return m;
}

const char* refusalName(Refusal refusal) {
  switch (refusal) {
    case Refusal::kNone:
      return "none";
    case Refusal::kUnsigned:
      return "unsigned";
    case Refusal::kBadSignature:
      return "bad signature";
    case Refusal::kHashMismatch:
      return "hash mismatch";
    case Refusal::kUnvalidated:
      return "unvalidated";
    case Refusal::kMalformed:
      return "malformed";
  }
  return "unknown";
}

std::string BundleVerdict::summary() const {
  if (accepted) return "accepted (signed by " + signed_by + ")";
  std::string out = msg("refused: ", refusalName(reason), " (");
  if (reason == Refusal::kUnvalidated)
    out += msg("cluster ", subject, ", check ", failed_check);
  else
    out += subject;
  out += ")";
  for (const BundleCheck& c : checks)
    if (!c.passed) return out + ": " + c.detail;
  return out;
}

BundleVerdict verifyBundle(const std::string& dir, const std::vector<PublicKey>& trusted_keys) {
  return verify(dir, trusted_keys, nullptr);
}

Manifest loadBundle(const std::string& dir, const std::vector<PublicKey>& trusted_keys) {
  Manifest m;
  const BundleVerdict v = verify(dir, trusted_keys, &m);
  if (!v.accepted) throw Error(msg("bundle ", dir, " ", v.summary()));
  return m;
}

std::string readBundleFile(const std::string& dir, const BundleFileRef& ref) {
  if (!isPlainBundleFileName(ref.file))
    throw Error(msg("bundle file '", ref.file, "': not a plain file name"));
  std::string bytes;
  const fs::path path = fs::path(dir) / ref.file;
  const Read r = readRegularFile(path, &bytes);
  if (r != Read::kOk) throw Error(msg("bundle file ", path.string(), ": ", readProblem(r)));
  const std::string actual = sha256Hex(bytes);
  if (actual != ref.sha256)
    throw Error(msg("bundle file ", path.string(), ": hash mismatch: sha256 ", actual,
                    ", manifest says ", ref.sha256));
  return bytes;
}

}  // namespace prec::deploy
