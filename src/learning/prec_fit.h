#pragma once
// PREC's reward learning on the frozen features, as one call: the initial assignment from a
// clustering method that sees labels only, the heads seeded from the run's seed, then leaky EM.
// The clustering experiment and the training pipeline both fit PREC through here.
#include <cstdint>
#include <functional>
#include <vector>

#include "learning/baselines/clustering_method.h"
#include "learning/leaky_em.h"
#include "learning/reward_heads.h"

namespace prec::learning {

struct PrecFit {
  std::vector<int> z0;  // the initial assignment
  RewardHeads heads;    // K trained ensembles
  LeakyEmResult em;     // final z, gamma, log-likelihoods, ELBO log
};

PrecFit fitPrec(const LabelledSegments& data, int k, std::uint64_t seed,
                const RewardHeadConfig& heads, const LeakyEmConfig& em, ClusteringMethod& init,
                const std::function<void(const ElboRecord&)>& on_record = {});

}  // namespace prec::learning
