#include "deploy/deploy_config.h"

namespace prec::deploy {

DeployConfig deployConfigFrom(const ConfigSection& section) {
  DeployConfig config;
  config.signing_key = section.get<std::string>("signing_key");
  if (config.signing_key.empty()) section.fail("signing_key", "is empty");
  config.public_keys = section.get<std::vector<std::string>>("public_keys");
  if (config.public_keys.empty())
    section.fail("public_keys", "is empty: no bundle could be trusted");
  for (const std::string& path : config.public_keys)
    if (path.empty()) section.fail("public_keys", "holds an empty path");
  const std::string empty = section.get<std::string>("empty_clusters");
  if (empty == "drop")
    config.empty_clusters = EmptyClusters::kDrop;
  else if (empty == "keep")
    config.empty_clusters = EmptyClusters::kKeep;
  else
    section.fail("empty_clusters", "is not one of drop, keep");
  const std::string failed = section.get<std::string>("failed_clusters");
  if (failed == "withhold")
    config.failed_clusters = FailedClusters::kWithhold;
  else if (failed == "include")
    config.failed_clusters = FailedClusters::kInclude;
  else
    section.fail("failed_clusters", "is not one of withhold, include");
  section.rejectUnknown();
  return config;
}

}  // namespace prec::deploy
