#include "deploy/served_bundle.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "deploy/signing.h"
#include "learning/spr.h"
#include "learning/spr_features.h"
#include "nn/ensemble.h"
#include "nn/serialize.h"
#include "util/error.h"

namespace prec::deploy {

namespace fs = std::filesystem;

namespace {

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Error(msg("cannot write ", path.string()));
}

// A bundle file's bytes, hash-checked as they are read, parsed as an object of kind `kind`.
template <typename T>
T readObject(const std::string& dir, const BundleFileRef& ref, const char* kind) {
  nn::ByteReader in = nn::parseImage(readBundleFile(dir, ref), kind, dir + "/" + ref.file);
  T object = T::read(in);
  in.expectEnd();
  return object;
}

}  // namespace

int ServedBundle::servedIndex(int cluster) const {
  for (std::size_t i = 0; i < served.size(); ++i)
    if (served[i] == cluster) return static_cast<int>(i);
  return -1;
}

std::vector<std::pair<std::string, int>> ServedBundle::manifestUsers() const {
  std::vector<std::pair<std::string, int>> out;
  for (const ClusterManifest& c : manifest.clusters)
    for (const std::string& u : c.users) out.emplace_back(u, c.index);
  return out;
}

ServedBundle loadServedBundle(const std::string& dir, const std::vector<PublicKey>& trusted_keys,
                              const data::Pool& pool, const std::string& pool_sha256) {
  ServedBundle b;
  b.dir = dir;
  b.verdict = verifyBundle(dir, trusted_keys);
  if (!b.verdict.accepted) throw Error(msg("bundle ", dir, " refused: ", b.verdict.summary()));
  b.manifest = loadBundle(dir, trusted_keys);
  const Manifest& m = b.manifest;
  if (m.env != pool.env)
    throw Error(msg("bundle ", dir, ": env '", m.env, "' is not the pool's env '", pool.env, "'"));
  if (m.pool_sha256 != pool_sha256)
    throw Error(msg("bundle ", dir, ": pool_sha256 ", m.pool_sha256,
                    " is not the served pool's sha256 ", pool_sha256,
                    " (segment ids would name other segments)"));
  std::vector<nn::Ensemble> heads;
  for (const ClusterManifest& c : m.clusters) {
    if (c.head) {
      b.assignable.push_back(c.index);
      heads.push_back(readObject<nn::Ensemble>(dir, *c.head, "ensemble"));
    }
    if (!c.served()) continue;
    b.served.push_back(c.index);
    b.policies.push_back(readObject<policy::Policy>(dir, *c.policy, "prec_policy"));
  }
  if (b.served.empty()) throw Error(msg("bundle ", dir, ": clusters: none is served"));
  for (const policy::Policy& p : b.policies)
    if (p.obsDim() != pool.obs_dim || p.actDim() != pool.act_dim)
      throw Error(msg("bundle ", dir, ": a policy takes ", p.obsDim(), " -> ", p.actDim(),
                      ", the pool's env has ", pool.obs_dim, " -> ", pool.act_dim));
  learning::Encoder encoder = readObject<learning::Encoder>(dir, m.encoder, "spr_encoder");
  const learning::SprTransitions tr = learning::poolTransitions(pool);
  b.assigner = std::make_unique<ClusterAssigner>(
      heads, learning::buildFeatureCache(encoder, tr.states, tr.actions, pool.segment_starts,
                                         pool.segment_length));
  return b;
}

void writeReceivedBundle(const std::string& dir, const ReceivedBundle& bundle) {
  for (std::size_t i = 0; i < bundle.files.size(); ++i)
    if (!isPlainBundleFileName(bundle.files[i].first))
      throw Error(msg("files[", i, "].path: '", bundle.files[i].first,
                      "' is not a plain bundle file name"));
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeFile(fs::path(dir) / kManifestFileName, bundle.manifest);
  if (!bundle.signature.empty()) {
    // The message carries the raw 64 bytes; a bundle on disk holds the signature file's text.
    // Anything of another length is kept as it came, so verification names it a bad signature.
    std::string text = bundle.signature;
    if (bundle.signature.size() == kSignatureBytes) {
      Signature s;
      std::copy(bundle.signature.begin(), bundle.signature.end(), s.begin());
      text = signatureFileText(s);
    }
    writeFile(fs::path(dir) / kSignatureFileName, text);
  }
  for (const auto& [name, bytes] : bundle.files) writeFile(fs::path(dir) / name, bytes);
}

void persistBundle(const std::string& src, const std::string& dst) {
  const fs::path target = fs::absolute(dst);
  const fs::path staging = target.string() + ".staging";
  const fs::path old = target.string() + ".old";
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  fs::remove_all(staging);
  fs::copy(src, staging, fs::copy_options::recursive);
  fs::remove_all(old);
  if (fs::exists(target)) fs::rename(target, old);
  fs::rename(staging, target);
  fs::remove_all(old);
}

std::string observationProblem(const float* values, std::size_t size, int obs_dim) {
  if (size != static_cast<std::size_t>(obs_dim))
    return msg("observation: ", size, " values, the policy takes ", obs_dim);
  for (std::size_t i = 0; i < size; ++i)
    if (!std::isfinite(values[i]))
      return msg("observation[", i, "]: ", values[i], " is not finite");
  return "";
}

}  // namespace prec::deploy
