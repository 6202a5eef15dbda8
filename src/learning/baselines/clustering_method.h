#pragma once
// One interface for every user-clustering method (the baselines of the seed's Table 1 and
// PREC itself), and a registry by name so the experiment runner loops over names. Each
// method lives in its own file and registers itself:
//   static const bool kRegistered = registerClusteringMethod("Random", &makeRandom);
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "learning/labelled_segments.h"

namespace prec::learning {

// What a method may see. Never the users' ground-truth weights.
struct ClusteringInputs {
  const LabelledSegments* data = nullptr;
  // S x 3 descriptors phi_e of each labelled segment: used only by the "(Axis)" baselines,
  // which the seed allows to see the feature axes (not the weights).
  const Eigen::MatrixXd* phi = nullptr;
};

class ClusteringMethod {
 public:
  virtual ~ClusteringMethod() = default;
  virtual std::string name() const = 0;
  // One cluster id in [0, k) per user. Ids a method leaves unused are empty clusters.
  virtual std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) = 0;
  // A JSON value describing the last cluster() call (PREC: its leaky-ELBO log).
  virtual std::string diagnosticsJson() const { return "null"; }
};

// The factory receives the whole (merged) config; methods read their own section.
using ClusteringFactory = std::function<std::unique_ptr<ClusteringMethod>(const YAML::Node&)>;

bool registerClusteringMethod(const std::string& name, ClusteringFactory factory);
// Registered names in the seed's Table 1 order (unknown extras after, alphabetically).
std::vector<std::string> clusteringMethodNames();
// Throws prec::Error naming the method and listing the known ones.
std::unique_ptr<ClusteringMethod> makeClusteringMethod(const std::string& name,
                                                       const YAML::Node& config);

// cfg[section][key] as T, or `fallback` when the section or key is absent.
template <typename T>
T configOr(const YAML::Node& cfg, const char* section, const char* key, const T& fallback) {
  if (!cfg || !cfg.IsMap()) return fallback;
  const YAML::Node s = cfg[section];
  if (!s || !s.IsMap()) return fallback;
  const YAML::Node v = s[key];
  return v ? v.as<T>() : fallback;
}

// Checks k against the number of users (1 <= k <= N) and the inputs a method needs.
void checkClusteringArgs(const ClusteringInputs& in, int k, bool needs_phi,
                         const std::string& method);

}  // namespace prec::learning
