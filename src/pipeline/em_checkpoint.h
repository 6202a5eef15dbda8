#pragma once
// The EM stage's checkpoint: the trained heads (one ensemble file per cluster) and the final
// assignment with its responsibilities and ELBO log (JSON). Reloading gives heads that score
// bit-identically to the ones trained, so a resumed run relabels the same rewards.
#include <string>
#include <vector>

#include "learning/leaky_em.h"
#include "learning/reward_heads.h"
#include "pipeline/run_dir.h"

namespace prec::pipeline {

struct EmCheckpoint {
  std::vector<std::string> user_ids;  // row i of z / gamma / log_lik
  learning::LeakyEmResult result;
};

bool hasEmCheckpoint(const RunDir& dir, int k);
void saveEmCheckpoint(const RunDir& dir, const learning::RewardHeads& heads,
                      const EmCheckpoint& em);
// `heads` must be constructed with the run's config, feature dim and K; its ensembles are
// replaced by the saved ones.
EmCheckpoint loadEmCheckpoint(const RunDir& dir, learning::RewardHeads& heads);

}  // namespace prec::pipeline
