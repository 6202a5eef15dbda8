// Manifest <-> JSON: a lossless round trip, and every missing, unknown, mistyped or inconsistent
// field named by its path.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "deploy/deploy_test_support.h"
#include "deploy/sha256.h"

namespace prec::deploy {
namespace {

using nlohmann::json;
using testing::errorOf;

// The sample with the hashes a writer would fill in.
Manifest hashedSample() {
  Manifest m = testing::sampleManifest();
  m.config_sha256 = sha256Hex(m.config_text);
  for (ClusterManifest& c : m.clusters) {
    if (c.policy) c.policy->sha256 = sha256Hex(c.policy->file);
    if (c.head) c.head->sha256 = sha256Hex(c.head->file);
  }
  m.encoder.sha256 = sha256Hex(m.encoder.file);
  m.report.sha256 = sha256Hex(m.report.file);
  return m;
}

std::string problemOf(const json& j) {
  const auto p = parseManifest(j.dump(), nullptr);
  return p ? p->field + ": " + p->why : "";
}

TEST(DeployManifest, RoundTripsEveryField) {
  Manifest m = hashedSample();
  m.clusters[1].validation.checks[1].value = std::nan("");
  m.clusters[1].validation.checks[1].passed = false;
  m.clusters[1].validation.passed = false;
  const std::string text = manifestToJson(m);
  const Manifest back = manifestFromJson(text);
  EXPECT_EQ(manifestToJson(back), text);
  EXPECT_EQ(back.run_id, "run-7");
  EXPECT_EQ(back.k, 3);
  EXPECT_EQ(back.env, "hopper");
  EXPECT_EQ(back.config_text, m.config_text);
  EXPECT_EQ(back.seeds.at("iql"), 18446744073709551615ull);
  EXPECT_EQ(back.clusters[0].users, (std::vector<std::string>{"u0", "u1"}));
  EXPECT_TRUE(back.clusters[2].empty);
  EXPECT_FALSE(back.clusters[2].policy.has_value());
  EXPECT_EQ(back.clusters[1].policy->file, "policy_1.bin");
  EXPECT_EQ(back.clusters[1].validation.checks[0].value, 1.5);
  EXPECT_TRUE(std::isnan(back.clusters[1].validation.checks[1].value));
  EXPECT_EQ(back.report.sha256, m.report.sha256);
  EXPECT_EQ(back.encoder.file, "encoder.bin");
  EXPECT_EQ(back.encoder.sha256, m.encoder.sha256);
  EXPECT_EQ(json::parse(text)["clusters"][1]["validation"]["checks"][1]["value"], nullptr);
}

TEST(DeployManifest, MissingUnknownAndMistypedFieldsAreNamedByPath) {
  const json good = json::parse(manifestToJson(hashedSample()));
  ASSERT_EQ(problemOf(good), "");

  json j = good;
  j["clusters"][1]["validation"]["checks"][0].erase("threshold");
  EXPECT_EQ(problemOf(j), "clusters[1].validation.checks[0].threshold: missing");

  j = good;
  j["clusters"][0]["policy"]["signature"] = "x";
  EXPECT_EQ(problemOf(j), "clusters[0].policy.signature: unknown field");

  j = good;
  j["extra"] = 1;
  EXPECT_EQ(problemOf(j), "extra: unknown field");

  j = good;
  j.erase("labels_sha256");
  EXPECT_EQ(problemOf(j), "labels_sha256: missing");

  j = good;
  j["clusters"][0]["empty"] = "no";
  EXPECT_EQ(problemOf(j), "clusters[0].empty: is \"no\", expected true or false");

  j = good;
  j["seeds"]["em"] = -1;
  EXPECT_EQ(problemOf(j), "seeds.em: is -1, expected a seed >= 0");

  j = good;
  j["format_version"] = 1;
  EXPECT_EQ(problemOf(j).rfind("format_version: is 1", 0), 0u) << problemOf(j);

  const std::string e = errorOf([&] { manifestFromJson("{\"k\": "); });
  EXPECT_NE(e.find("manifest.json: not valid JSON"), std::string::npos) << e;
}

TEST(DeployManifest, InconsistentFieldsAreNamed) {
  const json good = json::parse(manifestToJson(hashedSample()));
  json j = good;
  j["k"] = 2;
  EXPECT_EQ(problemOf(j), "clusters: has 3 entries, k is 2");

  j = good;
  j["clusters"][2]["index"] = 5;
  EXPECT_EQ(problemOf(j), "clusters[2].index: is 5, expected 2");

  j = good;
  j["clusters"][1]["users"] = {"u1"};
  EXPECT_EQ(problemOf(j), "clusters[1].users: user 'u1' is in two clusters");

  j = good;
  j["clusters"][1]["users"] = json::array();
  EXPECT_EQ(problemOf(j), "clusters[1].empty: is false with 0 users");

  j = good;
  j["clusters"][0]["head"] = nullptr;
  EXPECT_EQ(problemOf(j), "clusters[0].head: missing (policy and head come together)");

  j = good;
  j["clusters"][0]["policy"] = nullptr;
  j["clusters"][0]["head"] = nullptr;
  EXPECT_EQ(problemOf(j), "clusters[0].policy: missing for a cluster with users (not withheld)");

  // A withheld cluster: users, no policy, a failed validation (with or without its head).
  j["clusters"][0]["withheld"] = true;
  EXPECT_EQ(problemOf(j), "clusters[0].withheld: is true for a cluster that passed the gate");
  j["clusters"][0]["validation"]["passed"] = false;
  EXPECT_EQ(problemOf(j), "") << "a withheld cluster that failed the gate is well-formed";
  j["clusters"][0]["head"] = good["clusters"][0]["head"];
  EXPECT_EQ(problemOf(j), "") << "a withheld cluster keeps its head";
  j = good;
  j["clusters"][0]["withheld"] = true;
  j["clusters"][0]["validation"]["passed"] = false;
  EXPECT_EQ(problemOf(j), "clusters[0].withheld: is true for a cluster whose policy is bundled");

  j = good;
  j["clusters"][1]["policy"]["file"] = "../policy_0.bin";
  EXPECT_EQ(problemOf(j), "clusters[1].policy.file: '../policy_0.bin' is not a plain file name");

  j = good;
  j["clusters"][1]["head"]["file"] = "policy_0.bin";
  EXPECT_EQ(problemOf(j), "clusters[1].head.file: 'policy_0.bin' is named twice");

  j = good;
  j["report"]["sha256"] = "ABC";
  EXPECT_EQ(problemOf(j), "report.sha256: 'ABC' is not a sha256");
}

TEST(DeployManifest, PlainFileNames) {
  EXPECT_TRUE(isPlainBundleFileName("policy_0.bin"));
  EXPECT_TRUE(isPlainBundleFileName("report-v1.json"));
  EXPECT_FALSE(isPlainBundleFileName(""));
  EXPECT_FALSE(isPlainBundleFileName(".hidden"));
  EXPECT_FALSE(isPlainBundleFileName("a/b"));
  EXPECT_FALSE(isPlainBundleFileName("manifest.json"));
  EXPECT_FALSE(isPlainBundleFileName("manifest.sig"));
  EXPECT_FALSE(isPlainBundleFileName("a b"));
}

}  // namespace
}  // namespace prec::deploy
