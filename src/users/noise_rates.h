#pragma once
// The realised share of labels that the noise changed (paper: about 16% at level 1 and 28%
// at level 2). A label counts as changed when training sees something else than the clean
// label: its value differs or its weight is 0 (skip).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "data/label_io.h"
#include "data/pool.h"
#include "users/scripted_users.h"

namespace prec::users {

struct ChangeCounts {
  std::int64_t labels = 0;
  std::int64_t changed = 0;                       // value changed or weight 0
  std::int64_t value_changed = 0;                 // value differs from the clean label
  std::int64_t skipped = 0;                       // weight 0
  std::array<std::int64_t, 6> by_type{};          // labels per noise type
  std::array<std::int64_t, 6> changed_by_type{};  // changed labels per noise type

  void add(const ChangeCounts& o);
  double share() const { return labels ? double(changed) / labels : 0.0; }
};

ChangeCounts countChanges(const data::LabelSet& labels, const data::GroundTruth& truth);

// Change counts of the paper protocol on one pool: every distribution in distNames(), seeds
// 0..seeds-1, spec.users users with spec.labels_per_user labels each.
ChangeCounts poolChangeRates(const data::Pool& pool, const UsersConfig& cfg, SampleConfig spec,
                             int seeds);

}  // namespace prec::users
