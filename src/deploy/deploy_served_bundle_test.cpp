// The policy server's core pieces: the assignment table and its map layout, the observation
// check, a received bundle written out and verified, persisting a bundle, and the config loader.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "deploy/deploy_test_support.h"
#include "deploy/policy_server_config.h"
#include "deploy/served_bundle.h"
#include "deploy/user_table.h"

namespace prec::deploy {
namespace {

using testing::errorOf;
using testing::readAll;
using testing::writeAll;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("prec_served_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(UserTable, ManifestUsersThenALearnersTableThenOneUser) {
  UserTable t;
  t.reset(2, {{"a", 0}, {"b", 1}});
  EXPECT_EQ(t.find("a")->cluster, 0);
  EXPECT_DOUBLE_EQ(t.find("b")->gamma[1], 1.0);
  t.apply(2, {"a", "c"}, {1, 0}, {0.2f, 0.8f, 0.9f, 0.1f});
  EXPECT_EQ(t.find("a")->cluster, 1);
  EXPECT_NEAR(t.find("c")->gamma[0], 0.9, 1e-6);
  EXPECT_EQ(t.entries().size(), 3u);
  EXPECT_EQ(t.find("nobody"), nullptr);
}

TEST(UserTable, BadTablesNameTheFieldAndChangeNothing) {
  UserTable t;
  t.reset(2, {{"a", 0}});
  EXPECT_NE(errorOf([&] { t.apply(3, {"a"}, {0}, {}); }).find("cluster_assignment.k: 3"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              t.apply(2, {"a", "b"}, {0, 2}, {});
            }).find("cluster_assignment.clusters[1]: 2 is not in [0, 2)"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              t.apply(2, {"a"}, {1}, {0.5f});
            }).find("cluster_assignment.responsibilities: 1 values, need 1 x 2"),
            std::string::npos);
  EXPECT_EQ(t.find("a")->cluster, 0);
  EXPECT_EQ(t.find("b"), nullptr);
}

TEST(UserTable, LayoutOnTheSimplexOnlyWhenEveryUserHasWeights) {
  UserTable t;
  t.reset(2, {{"a", 0}, {"b", 1}});
  std::map<std::string, Eigen::Vector3d> w = {{"a", {1, 0, 0}}, {"b", {0, 1, 0}}};
  std::vector<MapPoint> p = t.layout(w);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].user_id, "a");
  EXPECT_NEAR(p[0].x, 0, 1e-12);  // corner (0, 0)
  EXPECT_NEAR(p[1].x, 1, 1e-12);  // corner (1, 0)
  w.erase("b");
  p = t.layout(w);  // falls back to the embedding: the two clusters sit apart
  EXPECT_GT(std::hypot(p[0].x - p[1].x, p[0].y - p[1].y), 0.1);
}

TEST(ObservationProblem, WrongSizeAndNonFiniteAreNamed) {
  const float ok[3] = {0, 1, 2}, nan[3] = {0, NAN, 2};
  EXPECT_EQ(observationProblem(ok, 3, 3), "");
  EXPECT_EQ(observationProblem(ok, 2, 3), "observation: 2 values, the policy takes 3");
  EXPECT_EQ(observationProblem(nan, 3, 3), "observation[1]: nan is not finite");
}

TEST(ReceivedBundle, WrittenOutItVerifiesAndTamperingIsRefused) {
  const fs::path root = scratch("received");
  const auto keys = generateKeyPair((root / "keys").string());
  const std::vector<PublicKey> trusted = {loadPublicKey(keys.public_key)};
  const fs::path original = root / "original";
  writeBundle(original.string(), testing::sampleManifest(),
              testing::payloadsFor(testing::sampleManifest()), keys.secret_key);
  ReceivedBundle r;
  r.manifest = readAll(original / kManifestFileName);
  std::string why;
  const auto sig = parseSignatureFile(readAll(original / kSignatureFileName), &why);
  ASSERT_TRUE(sig.has_value()) << why;
  r.signature.assign(sig->begin(), sig->end());
  for (const auto& e : fs::directory_iterator(original)) {
    const std::string name = e.path().filename().string();
    if (name != kManifestFileName && name != kSignatureFileName)
      r.files.emplace_back(name, readAll(e.path()));
  }
  const std::string dir = (root / "in").string();
  writeReceivedBundle(dir, r);
  EXPECT_TRUE(verifyBundle(dir, trusted).accepted) << verifyBundle(dir, trusted).summary();

  ReceivedBundle unsigned_bundle = r;
  unsigned_bundle.signature.clear();
  writeReceivedBundle(dir, unsigned_bundle);
  EXPECT_EQ(verifyBundle(dir, trusted).reason, Refusal::kUnsigned);

  ReceivedBundle short_sig = r;
  short_sig.signature.resize(10);
  writeReceivedBundle(dir, short_sig);
  EXPECT_EQ(verifyBundle(dir, trusted).reason, Refusal::kBadSignature);

  ReceivedBundle flipped = r;
  flipped.files.front().second[0] ^= 1;
  writeReceivedBundle(dir, flipped);
  EXPECT_EQ(verifyBundle(dir, trusted).reason, Refusal::kHashMismatch);

  ReceivedBundle escape = r;
  escape.files.emplace_back("../outside", "x");
  EXPECT_NE(errorOf([&] {
              writeReceivedBundle(dir, escape);
            }).find("files[" + std::to_string(r.files.size()) + "].path: '../outside'"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(root / "outside"));

  // Persisting replaces the whole directory: no file of the previous bundle survives.
  const std::string kept = (root / "kept").string();
  fs::create_directories(kept);
  writeAll(fs::path(kept) / "stale.bin", "old");
  persistBundle(original.string(), kept);
  EXPECT_FALSE(fs::exists(fs::path(kept) / "stale.bin"));
  EXPECT_TRUE(verifyBundle(kept, trusted).accepted);
  fs::remove_all(root);
}

TEST(PolicyServerConfig, RequiresEveryKeyAndChecksRanges) {
  const std::string ok =
      "bundle_dir: ''\npublic_keys: [k.pub]\naccepted_bundle_dir: acc\npool: p.h5\n"
      "label_store: ''\nmin_labels: 3\nsuggest: 5\nobservation_queue_size: 10\nobservation_poll: "
      "0.0\nobservation_inline: false\n"
      "action_queue_size: 10\nbundle_queue_size: 2\ndiagnostics_period: 1.0\n"
      "latency_buckets_us: [10, 100]\nmap_frame: world\nmap_scale: 1\nmap_height: 1\n"
      "sphere_diameter: 0.1\n";
  EXPECT_EQ(policyServerConfigFrom(Config::parse(ok, "t").root()).min_labels, 3);
  const auto bad = [&](const std::string& from, const std::string& to) {
    std::string y = ok;
    y.replace(y.find(from), from.size(), to);
    return errorOf([&] { policyServerConfigFrom(Config::parse(y, "t").root()); });
  };
  EXPECT_NE(bad("min_labels: 3", "min_labels: 0").find("min_labels"), std::string::npos);
  EXPECT_NE(bad("public_keys: [k.pub]", "public_keys: []").find("public_keys"), std::string::npos);
  EXPECT_NE(bad("[10, 100]", "[100, 10]").find("latency_buckets_us"), std::string::npos);
  EXPECT_NE(bad("suggest: 5\n", "").find("suggest: missing"), std::string::npos);
  EXPECT_NE(
      bad("observation_poll: 0.0", "observation_poll: -0.001").find("observation_poll: -0.001"),
      std::string::npos);
  EXPECT_NE(bad("suggest: 5\n", "suggest: 5\nsugest: 1\n").find("sugest"), std::string::npos);
  EXPECT_NE(
      bad("observation_inline: false", "observation_inline: maybe").find("observation_inline"),
      std::string::npos);
  std::string inline_yaml = ok;
  inline_yaml.replace(inline_yaml.find("observation_inline: false"), 25,
                      "observation_inline: true");
  EXPECT_TRUE(policyServerConfigFrom(Config::parse(inline_yaml, "t").root()).observation_inline);
  EXPECT_FALSE(policyServerConfigFrom(Config::parse(ok, "t").root()).observation_inline);
}

}  // namespace
}  // namespace prec::deploy
