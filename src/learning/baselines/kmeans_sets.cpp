// K-Means on the users' sets of preferred and dispreferred trajectories. A trajectory is
// represented by the mean of its frozen SPR features over the segment (the same encoder PREC
// uses); a set by its centroid. The user vector is [centroid(good), centroid(bad)], columns
// standardised, clustered with the shared k-means.
#include "learning/baselines/clustering_method.h"
#include "learning/baselines/kmeans.h"
#include "learning/baselines/user_features.h"

namespace prec::learning {
namespace {

class KMeansSets : public ClusteringMethod {
 public:
  explicit KMeansSets(int restarts) : restarts_(restarts) {}
  std::string name() const override { return "K-Means"; }
  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, false, name());
    const GoodBadMeans sets = goodBadMeans(*in.data, segmentMeanFeatures(*in.data));
    Eigen::MatrixXd x(sets.good.rows(), sets.good.cols() * 2);
    x << sets.good, sets.bad;
    return kmeans(standardizeColumns(x), k, seed, restarts_).labels;
  }

 private:
  int restarts_;
};

const bool kRegistered = registerClusteringMethod("K-Means", [](const ClusteringConfig& c) {
  return std::make_unique<KMeansSets>(c.baselines.kmeans_restarts);
});

}  // namespace
}  // namespace prec::learning
