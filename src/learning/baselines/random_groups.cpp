// Random: users shuffled (seeded) and dealt into k groups of equal size (sizes differ by at
// most one when k does not divide N).
#include <algorithm>
#include <numeric>
#include <random>

#include "learning/baselines/clustering_method.h"

namespace prec::learning {
namespace {

class RandomGroups : public ClusteringMethod {
 public:
  std::string name() const override { return "Random"; }
  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, false, name());
    const int n = in.data->num_users;
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> z(n);
    for (int i = 0; i < n; ++i) z[order[i]] = i % k;
    return z;
  }
};

const bool kRegistered = registerClusteringMethod(
    "Random", [](const ClusteringConfig&) { return std::make_unique<RandomGroups>(); });

}  // namespace
}  // namespace prec::learning
