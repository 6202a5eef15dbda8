#pragma once
// Shared by the deploy tests: a scratch directory per test, a small signed-bundle scenario with
// fake payload files (the tests do not depend on the policy module), and byte flipping.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "deploy/bundle.h"
#include "deploy/manifest.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec::deploy::testing {

using prec::errorOf;

namespace fs = std::filesystem;

inline std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void writeAll(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

inline ValidationCheck check(const std::string& name, double threshold, double value) {
  const bool passed = value >= threshold;
  return {name, threshold, value, passed, passed ? "" : "below threshold"};
}

// K = 3: cluster 0 serves u0 and u1, cluster 1 serves u2, cluster 2 ended EM empty and is
// dropped (no files). Every served cluster passed its two checks.
inline Manifest sampleManifest() {
  Manifest m;
  m.run_id = "run-7";
  m.k = 3;
  m.env = "hopper";
  m.config_text = "iql: {steps: 10}\n";
  m.pool_sha256 = std::string(64, 'a');
  m.labels_sha256 = std::string(64, 'b');
  m.code_version = "0123abc";
  m.seeds = {{"em", 3}, {"iql", 18446744073709551615ull}, {"spr", 0}};
  for (int k = 0; k < 3; ++k) {
    ClusterManifest c;
    c.index = k;
    if (k < 2) {
      c.users = k == 0 ? std::vector<std::string>{"u0", "u1"} : std::vector<std::string>{"u2"};
      c.policy = BundleFileRef{"policy_" + std::to_string(k) + ".bin", ""};
      c.head = BundleFileRef{"head_" + std::to_string(k) + ".bin", ""};
      c.validation.checks = {check("return", 0.3, 0.5 + k), check("welfare_gain", 0.0, 0.1)};
      c.validation.passed = true;
    } else {
      c.empty = true;
    }
    m.clusters.push_back(c);
  }
  m.encoder = BundleFileRef{"encoder.bin", ""};
  m.report = BundleFileRef{"validation_report.json", ""};
  return m;
}

// Fake payloads for every file a manifest names, distinct per file.
inline std::vector<BundleFile> payloadsFor(const Manifest& m) {
  std::vector<BundleFile> files;
  auto add = [&](const BundleFileRef& ref) {
    std::string bytes = "payload of " + ref.file + "\n";
    for (int i = 0; i < 40; ++i)
      bytes.push_back(static_cast<char>((i * 37 + ref.file.size()) & 0xff));
    files.push_back(BundleFile::withContents(ref.file, bytes));
  };
  for (const ClusterManifest& c : m.clusters) {
    if (c.policy) add(*c.policy);
    if (c.head) add(*c.head);
  }
  add(m.encoder);
  add(m.report);
  return files;
}

class DeployTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prec_deploy_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace prec::deploy::testing
