#include "users/noise_rates.h"

#include "users/preference_dists.h"

namespace prec::users {

void ChangeCounts::add(const ChangeCounts& o) {
  labels += o.labels;
  changed += o.changed;
  value_changed += o.value_changed;
  skipped += o.skipped;
  for (std::size_t t = 0; t < by_type.size(); ++t) {
    by_type[t] += o.by_type[t];
    changed_by_type[t] += o.changed_by_type[t];
  }
}

ChangeCounts countChanges(const data::LabelSet& labels, const data::GroundTruth& truth) {
  data::validate(truth, labels);
  ChangeCounts c;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto type = static_cast<std::size_t>(truth.noise_type[i]);
    const bool value = labels.value[i] != truth.clean_value[i];
    const bool skip = labels.weight[i] == 0.0f;
    ++c.labels;
    ++c.by_type[type];
    c.value_changed += value;
    c.skipped += skip;
    if (value || skip) {
      ++c.changed;
      ++c.changed_by_type[type];
    }
  }
  return c;
}

ChangeCounts poolChangeRates(const data::Pool& pool, const UsersConfig& cfg, SampleConfig spec,
                             int seeds) {
  ChangeCounts total;
  for (const auto& dist : distNames()) {
    spec.dist = dist;
    for (int s = 0; s < seeds; ++s) {
      spec.seed = static_cast<std::uint64_t>(s);
      const SampledLabels out = sampleUsers(spec, pool, cfg);
      total.add(countChanges(out.labels, out.truth));
    }
  }
  return total;
}

}  // namespace prec::users
