#pragma once
// The deployer's settings (the `deploy:` section of config/paper.yaml).
#include <string>
#include <vector>

#include "util/config.h"

namespace prec::deploy {

// What the deployer does with a cluster that ended EM with no users. (em.empty_clusters is a
// different knob: what EM itself does with such a cluster while fitting.)
enum class EmptyClusters {
  kDrop,  // no policy and no head in the bundle; the cluster is not served
  kKeep,  // its policy is bundled and validated like any other
};

// What the deployer does with a cluster with users whose policy failed the validation gate.
enum class FailedClusters {
  kWithhold,  // the bundle carries no policy for it: its users are assigned but not served
  kInclude,   // its policy is bundled, so the whole bundle is refused as unvalidated
};

struct DeployConfig {
  // Paths relative to the working directory, or absolute.
  std::string signing_key;               // the Ed25519 secret key that signs bundles
  std::vector<std::string> public_keys;  // the keys a bundle's signature is checked against
  EmptyClusters empty_clusters = EmptyClusters::kDrop;
  FailedClusters failed_clusters = FailedClusters::kWithhold;
};

// Throws prec::Error naming the key: empty_clusters other than drop | keep, failed_clusters
// other than withhold | include, no public key, an empty path.
DeployConfig deployConfigFrom(const ConfigSection& section);

}  // namespace prec::deploy
