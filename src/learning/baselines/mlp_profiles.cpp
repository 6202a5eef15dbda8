// MLP: one MLP per user predicts that user's labels; its score profile over all labelled
// trajectories is compared across users by Pearson correlation. Each profile is centred and
// scaled to unit norm, where the squared Euclidean distance is 2 (1 - r): k-means on these
// vectors groups users by correlation. To keep 30 per-user fits cheap, a trajectory enters
// the MLP as the mean of its frozen SPR features over the segment (baselines.mlp_* keys).
#include <algorithm>
#include <numeric>
#include <random>

#include "learning/baselines/clustering_method.h"
#include "learning/baselines/kmeans.h"
#include "nn/adamw.h"
#include "nn/losses.h"
#include "nn/mlp.h"
#include "nn/rng.h"

namespace prec::learning {
namespace {

class MlpProfiles : public ClusteringMethod {
 public:
  explicit MlpProfiles(const BaselinesConfig& c) : config_(c) {}
  std::string name() const override { return "MLP"; }

  std::vector<int> cluster(const ClusteringInputs& in, int k, std::uint64_t seed) override {
    checkClusteringArgs(in, k, false, name());
    const LabelledSegments& data = *in.data;
    const nn::Matrix segs = segmentMeanFeatures(data).transpose().cast<float>();  // d x S
    const auto by_user = labelsByUser(data);
    Eigen::MatrixXd profiles(data.num_users, segs.cols());
    for (int u = 0; u < data.num_users; ++u) {
      const Eigen::RowVectorXd p = fitProfile(data, segs, by_user[u], nn::deriveSeed(seed, u));
      const Eigen::RowVectorXd centred = p.array() - p.mean();
      const double norm = centred.norm();
      profiles.row(u) = norm > 1e-12 ? Eigen::RowVectorXd(centred / norm) : centred;
    }
    return kmeans(profiles, k, seed, config_.kmeans_restarts).labels;
  }

 private:
  Eigen::RowVectorXd fitProfile(const LabelledSegments& data, const nn::Matrix& segs,
                                const std::vector<int>& labels, std::uint64_t seed) const {
    nn::MlpConfig mc;
    mc.sizes.push_back(static_cast<int>(segs.rows()));
    for (int h : config_.mlp_hidden) mc.sizes.push_back(h);
    mc.sizes.push_back(1);
    nn::Mlp net(mc, seed);
    nn::AdamWConfig ac;
    ac.lr = config_.mlp_lr;
    ac.weightDecay = config_.mlp_weight_decay;
    nn::AdamW opt(ac, net.numParams());
    std::vector<int> used;
    for (int m : labels)
      if (data.weight[m] > 0) used.push_back(m);
    if (!used.empty()) {
      const int n = static_cast<int>(used.size());
      nn::Matrix x(segs.rows(), n), d_out(1, n);
      nn::Vector y(n), w(n);
      for (int j = 0; j < n; ++j) {
        x.col(j) = segs.col(data.segment[used[j]]);
        y[j] = data.value[used[j]];
        w[j] = data.weight[used[j]];
      }
      for (int e = 0; e < config_.mlp_epochs; ++e) {
        nn::bceWithLogits<float>(net.forward(x, true), y, w, d_out);
        net.backward(d_out);
        opt.step(net);
      }
    }
    return net.forward(segs, false).cast<double>();
  }

  BaselinesConfig config_;
};

const bool kRegistered = registerClusteringMethod(
    "MLP", [](const ClusteringConfig& c) { return std::make_unique<MlpProfiles>(c.baselines); });

}  // namespace
}  // namespace prec::learning
