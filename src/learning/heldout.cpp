#include "learning/heldout.h"

#include <algorithm>
#include <cmath>

#include "learning/leaky_em.h"
#include "nn/rng.h"
#include "util/error.h"

namespace prec::learning {
namespace {

constexpr std::uint64_t kStreamHeldOut = 0x68656c646f7574ULL;  // "heldout"
// The partition's heads: their initial weights, then their M-step.
constexpr std::uint64_t kStreamPartitionHeads = 1;
constexpr std::uint64_t kStreamPartitionMStep = 2;

void appendLabel(const data::LabelSet& from, std::size_t m, data::LabelSet& to) {
  to.user.push_back(from.user[m]);
  to.segment.push_back(from.segment[m]);
  to.value.push_back(from.value[m]);
  to.weight.push_back(from.weight[m]);
}

}  // namespace

int heldOutCount(int labels, double share) {
  if (!(share >= 0 && share < 1))
    throw Error(msg("heldout_share: value ", share, " is not in [0, 1)"));
  if (labels <= 1) return 0;
  const int rounded = static_cast<int>(std::floor(share * labels + 0.5));
  return std::min(rounded, labels - 1);
}

HeldOutSplit splitHeldOut(const data::LabelSet& labels, double share, std::uint64_t seed) {
  data::validate(labels);
  heldOutCount(0, share);  // validates share even for an empty set
  const int users = static_cast<int>(labels.user_ids.size());
  std::vector<std::vector<std::size_t>> by_user(users);
  for (std::size_t m = 0; m < labels.size(); ++m) by_user[labels.user[m]].push_back(m);

  std::vector<char> held(labels.size(), 0);
  const std::uint64_t base = nn::deriveSeed(seed, kStreamHeldOut);
  for (int i = 0; i < users; ++i) {
    std::vector<std::size_t>& mine = by_user[i];
    const int count = heldOutCount(static_cast<int>(mine.size()), share);
    // Partial Fisher-Yates: the first `count` entries become a uniform sample.
    nn::SplitMix64 rng(nn::deriveSeed(base, static_cast<std::uint64_t>(i)));
    for (int j = 0; j < count; ++j) {
      const std::size_t pick = j + rng.next() % (mine.size() - j);
      std::swap(mine[j], mine[pick]);
      held[mine[j]] = 1;
    }
  }

  HeldOutSplit out;
  for (data::LabelSet* half : {&out.train, &out.heldout}) {
    half->meta = labels.meta;
    half->user_ids = labels.user_ids;
  }
  for (std::size_t m = 0; m < labels.size(); ++m)
    appendLabel(labels, m, held[m] ? out.heldout : out.train);
  return out;
}

HeldOutAccuracy heldOutAccuracy(RewardHeads& heads, int k, const LabelledSegments& heldout,
                                const std::vector<int>& users) {
  if (k < 0 || k >= heads.numClusters())
    throw Error(msg("held-out accuracy: cluster ", k, " is not in [0, ", heads.numClusters(), ")"));
  validate(heldout);
  std::vector<char> member(heldout.num_users, 0);
  for (int u : users) {
    if (u < 0 || u >= heldout.num_users)
      throw Error(msg("held-out accuracy: user ", u, " is not in [0, ", heldout.num_users, ")"));
    member[u] = 1;
  }
  HeldOutAccuracy out;
  if (heldout.numLabels() == 0) return out;
  const Eigen::MatrixXd scores = heads.segmentScores(heldout);  // (K * E) x S
  const int e_count = heads.ensembleSize();
  const Eigen::VectorXd mean =
      scores.middleRows(static_cast<Eigen::Index>(k) * e_count, e_count).colwise().mean();
  for (int m = 0; m < heldout.numLabels(); ++m) {
    const float y = heldout.value[m];
    if (!member[heldout.user[m]] || heldout.weight[m] != 1.0f || (y != 0.0f && y != 1.0f)) continue;
    ++out.counted;
    if ((mean[heldout.segment[m]] > 0) == (y == 1.0f)) ++out.correct;
  }
  if (out.counted > 0) out.accuracy = static_cast<double>(out.correct) / out.counted;
  return out;
}

HeldOutAccuracy partitionHeldOutAccuracy(const LabelledSegments& train,
                                         const LabelledSegments& heldout, const std::vector<int>& z,
                                         int k, const RewardHeadConfig& config, int epochs,
                                         std::uint64_t seed) {
  if (static_cast<int>(z.size()) != train.num_users)
    throw Error(msg("held-out accuracy: the partition has ", z.size(), " users, the labels ",
                    train.num_users));
  std::vector<std::vector<int>> members(k);
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (z[i] < 0 || z[i] >= k)
      throw Error(
          msg("held-out accuracy: user ", i, " is in cluster ", z[i], ", not in [0, ", k, ")"));
    members[z[i]].push_back(static_cast<int>(i));
  }
  RewardHeads heads(config, train.featureDim(), k, nn::deriveSeed(seed, kStreamPartitionHeads));
  leakyMStep(train, heads, z, 0.0, epochs, nn::deriveSeed(seed, kStreamPartitionMStep));
  HeldOutAccuracy total;
  for (int c = 0; c < k; ++c) {
    if (members[c].empty()) continue;
    const HeldOutAccuracy a = heldOutAccuracy(heads, c, heldout, members[c]);
    total.correct += a.correct;
    total.counted += a.counted;
  }
  if (total.counted > 0) total.accuracy = static_cast<double>(total.correct) / total.counted;
  return total;
}

}  // namespace prec::learning
