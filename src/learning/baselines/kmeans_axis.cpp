// K-Means (Axis): the preference direction d_i = mean phi(good) - mean phi(bad) of each user,
// clustered with the shared k-means. phi lives in [0,1]^3 already, so d_i is not rescaled.
#include "learning/baselines/clustering_method.h"
#include "learning/baselines/kmeans.h"
#include "learning/baselines/user_features.h"

namespace prec::learning {
namespace {

class KMeansAxis : public ClusteringMethod {
 public:
  explicit KMeansAxis(int restarts) : restarts_(restarts) {}
  std::string name() const override { return "K-Means (Axis)"; }
  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, true, name());
    const GoodBadMeans sets = goodBadMeans(*in.data, *in.phi);
    return kmeans(sets.good - sets.bad, k, seed, restarts_).labels;
  }

 private:
  int restarts_;
};

const bool kRegistered = registerClusteringMethod("K-Means (Axis)", [](const ClusteringConfig& c) {
  return std::make_unique<KMeansAxis>(c.baselines.kmeans_restarts);
});

}  // namespace
}  // namespace prec::learning
