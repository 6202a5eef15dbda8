// The deploy: section: read from paper.yaml, with bad values and unknown keys named.
#include <gtest/gtest.h>

#include "deploy/deploy_config.h"
#include "deploy/deploy_test_support.h"

namespace prec::deploy {
namespace {

using testing::errorOf;

DeployConfig fromYaml(const std::string& yaml) {
  return deployConfigFrom(Config::parse(yaml, "test.yaml").section("deploy"));
}

TEST(DeployConfigTest, PaperYamlHasADeploySection) {
  const Config c = Config::load(std::string(PREC_TEST_ROOT) + "/config/paper.yaml");
  const DeployConfig d = deployConfigFrom(c.section("deploy"));
  EXPECT_FALSE(d.signing_key.empty());
  EXPECT_FALSE(d.public_keys.empty());
}

TEST(DeployConfigTest, ReadsEveryKey) {
  const DeployConfig d = fromYaml(
      "deploy: {signing_key: k/s.key, public_keys: [a.pub, /b.pub], empty_clusters: keep, "
      "failed_clusters: include}\n");
  EXPECT_EQ(d.signing_key, "k/s.key");
  EXPECT_EQ(d.public_keys, (std::vector<std::string>{"a.pub", "/b.pub"}));
  EXPECT_EQ(d.empty_clusters, EmptyClusters::kKeep);
  EXPECT_EQ(d.failed_clusters, FailedClusters::kInclude);
  EXPECT_EQ(fromYaml("deploy: {signing_key: s, public_keys: [p], empty_clusters: drop, "
                     "failed_clusters: withhold}\n")
                .empty_clusters,
            EmptyClusters::kDrop);
}

TEST(DeployConfigTest, BadValuesAndUnknownKeysAreNamed) {
  std::string e = errorOf([] {
    fromYaml(
        "deploy: {signing_key: s, public_keys: [p], empty_clusters: reassign, failed_clusters: "
        "withhold}\n");
  });
  EXPECT_NE(e.find("deploy.empty_clusters: reassign is not one of drop, keep"), std::string::npos)
      << e;
  e = errorOf([] {
    fromYaml(
        "deploy: {signing_key: s, public_keys: [], empty_clusters: drop, failed_clusters: "
        "withhold}\n");
  });
  EXPECT_NE(e.find("deploy.public_keys"), std::string::npos) << e;
  e = errorOf([] {
    fromYaml(
        "deploy: {signing_key: s, public_keys: [p], empty_clusters: drop, failed_clusters: "
        "withhold, sign: true}\n");
  });
  EXPECT_NE(e.find("deploy.sign"), std::string::npos) << e;
  e = errorOf([] {
    fromYaml("deploy: {public_keys: [p], empty_clusters: drop, failed_clusters: withhold}\n");
  });
  EXPECT_NE(e.find("deploy.signing_key: missing"), std::string::npos) << e;
}

}  // namespace
}  // namespace prec::deploy
