// PREC behind the clustering interface: leaky EM with reward heads on the frozen features.
// The initial assignment comes from the clustering method named by em.init (default
// "K-Means": users' good/bad centroids of SPR features, which uses labels only, never phi or
// ground truth), seeded with the run's seed; the heads are seeded from the same seed.
#include <sstream>

#include "learning/baselines/clustering_method.h"
#include "learning/leaky_em.h"
#include "nn/rng.h"

namespace prec::learning {
namespace {

class PrecClustering : public ClusteringMethod {
 public:
  explicit PrecClustering(const YAML::Node& cfg)
      : config_(cfg), heads_(rewardHeadConfigFrom(cfg)), em_(leakyEmConfigFrom(cfg)) {}
  std::string name() const override { return "PREC"; }

  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, false, name());
    std::vector<int> z0 = makeClusteringMethod(em_.init, config_)->cluster(in, k, seed);
    RewardHeads heads(heads_, in.data->featureDim(), k, nn::deriveSeed(seed, 7));
    LeakyEmConfig em = em_;
    em.seed = nn::deriveSeed(seed, em_.seed);
    LeakyEmResult result = runLeakyEm(*in.data, heads, std::move(z0), em);
    log_ = std::move(result.elbo_log);
    return result.z;
  }

  std::string diagnosticsJson() const override {
    std::ostringstream out;
    out.precision(10);
    out << "{\"elbo_log\": [";
    for (std::size_t i = 0; i < log_.size(); ++i) {
      const ElboRecord& r = log_[i];
      out << (i ? ", " : "") << "{\"iteration\": " << r.iteration << ", \"phase\": \"" << r.phase
          << "\", \"elbo\": " << r.elbo << ", \"non_empty\": " << r.non_empty
          << ", \"reassigned\": " << r.reassigned << ", \"loss\": " << r.loss << "}";
    }
    out << "]}";
    return out.str();
  }

 private:
  YAML::Node config_;
  RewardHeadConfig heads_;
  LeakyEmConfig em_;
  std::vector<ElboRecord> log_;
};

const bool kRegistered = registerClusteringMethod(
    "PREC", [](const YAML::Node& cfg) { return std::make_unique<PrecClustering>(cfg); });

}  // namespace
}  // namespace prec::learning
