#include "learning/prec_fit.h"

#include "nn/rng.h"

namespace prec::learning {
namespace {
// Seed streams derived from the run's seed: the heads' initialisation.
constexpr std::uint64_t kHeadInitStream = 7;
}  // namespace

PrecFit fitPrec(const LabelledSegments& data, int k, std::uint64_t seed,
                const RewardHeadConfig& heads, const LeakyEmConfig& em, ClusteringMethod& init,
                const std::function<void(const ElboRecord&)>& on_record) {
  PrecFit fit;
  fit.z0 = init.cluster({&data, nullptr}, k, seed);
  fit.heads = RewardHeads(heads, data.featureDim(), k, nn::deriveSeed(seed, kHeadInitStream));
  LeakyEmConfig run = em;
  run.seed = nn::deriveSeed(seed, em.seed);
  fit.em = runLeakyEm(data, fit.heads, fit.z0, run, on_record);
  return fit;
}

}  // namespace prec::learning
