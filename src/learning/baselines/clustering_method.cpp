#include "learning/baselines/clustering_method.h"

#include <algorithm>
#include <map>

#include "util/error.h"

namespace prec::learning {
namespace {

std::map<std::string, ClusteringFactory>& registry() {
  static std::map<std::string, ClusteringFactory> table;
  return table;
}

// Table 1's row order.
const std::vector<std::string> kTableOrder = {"Random",         "K-Means",          "MLP",
                                              "K-Means (Axis)", "W-K-Means (Axis)", "PREC"};

}  // namespace

bool registerClusteringMethod(const std::string& name, ClusteringFactory factory) {
  registry()[name] = std::move(factory);
  return true;
}

std::vector<std::string> clusteringMethodNames() {
  std::vector<std::string> out;
  for (const auto& n : kTableOrder)
    if (registry().count(n)) out.push_back(n);
  for (const auto& [n, f] : registry())
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

std::unique_ptr<ClusteringMethod> makeClusteringMethod(const std::string& name,
                                                       const YAML::Node& config) {
  auto it = registry().find(name);
  if (it == registry().end()) {
    std::string known;
    for (const auto& n : clusteringMethodNames()) known += (known.empty() ? "" : ", ") + n;
    throw Error(msg("clustering method '", name, "' is not one of: ", known));
  }
  return it->second(config);
}

void checkClusteringArgs(const ClusteringInputs& in, int k, bool needs_phi,
                         const std::string& method) {
  if (in.data == nullptr) throw Error(msg(method, ": no labelled data given"));
  if (k < 1 || k > in.data->num_users)
    throw Error(msg(method, ": k ", k, " is not in [1, ", in.data->num_users, "] (users)"));
  if (needs_phi) {
    if (in.phi == nullptr) throw Error(msg(method, ": needs the segment descriptors phi"));
    if (in.phi->rows() != in.data->numSegments())
      throw Error(msg(method, ": phi has ", in.phi->rows(), " rows for ", in.data->numSegments(),
                      " segments"));
  }
}

}  // namespace prec::learning
