#pragma once
// Held-out labels for the validation gate: a fixed share of every user's labels is kept out
// of training, and a cluster's reward head is later scored on the held-out labels of the users
// it serves. Learning side only: labels, never ground truth.
#include <cstdint>
#include <vector>

#include "data/label_io.h"
#include "learning/labelled_segments.h"
#include "learning/reward_heads.h"

namespace prec::learning {

struct HeldOutSplit {
  data::LabelSet train;    // same meta and user_ids as the input
  data::LabelSet heldout;  // same meta and user_ids as the input
};

// How many of a user's n labels are held out: round(share * n) (halves round up), but at most
// n - 1, so every user with a label keeps at least one for training. share 0.2: 50 -> 10,
// 7 -> 1, 8 -> 2, 1 -> 0.
int heldOutCount(int labels, double share);

// Holds out heldOutCount(n_i, share) labels of each user i (skipped labels included), chosen
// uniformly with a stream seeded by (seed, user row) so one user's split does not depend on
// another's labels. Both halves keep the input's label order. Deterministic for a seed.
// Throws prec::Error naming heldout_share when share is not in [0, 1).
HeldOutSplit splitHeldOut(const data::LabelSet& labels, double share, std::uint64_t seed);

struct HeldOutAccuracy {
  double accuracy = 0;  // correct / counted; 0 when nothing counted
  int correct = 0;
  int counted = 0;  // held-out labels of the cluster's users with value 0 or 1 and weight 1
};

// Scores cluster k's head on `heldout` (built from the held-out LabelSet): a label counts when
// its user is one of `users` (rows of heldout.num_users), its value is 0 or 1 and its weight 1;
// it is correct when the ensemble's mean segment score predicts it, score > 0 <=> label 1.
// Labels of 0.5 and skipped labels do not count. Throws prec::Error naming the cluster or the
// user when either is out of range.
HeldOutAccuracy heldOutAccuracy(RewardHeads& heads, int k, const LabelledSegments& heldout,
                                const std::vector<int>& users);

// The held-out accuracy of a hard partition, for comparing clustering methods that have no
// reward heads of their own: one head ensemble per cluster of `z` (K clusters) is fitted on
// that cluster's users' training labels alone (the M-step with nu = 0, `epochs` epochs, seeded),
// and every user's held-out labels are scored by their cluster's head. The result pools all
// clusters' counted labels. Throws prec::Error when z's size is not train.num_users or a
// cluster index is outside [0, K).
HeldOutAccuracy partitionHeldOutAccuracy(const LabelledSegments& train,
                                         const LabelledSegments& heldout, const std::vector<int>& z,
                                         int k, const RewardHeadConfig& config, int epochs,
                                         std::uint64_t seed);

}  // namespace prec::learning
