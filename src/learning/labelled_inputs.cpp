#include "learning/labelled_inputs.h"

#include <unordered_map>

#include "learning/spr_features.h"
#include "util/error.h"

namespace prec::learning {

LabelledSegments labelledSegmentsFrom(const data::LabelSet& labels, const data::Pool& pool,
                                      Encoder& encoder, std::vector<std::int64_t>* pool_rows) {
  std::unordered_map<std::int64_t, int> index;  // pool row -> distinct segment
  std::vector<std::int64_t> rows, starts;
  LabelledSegments d;
  d.num_users = static_cast<int>(labels.user_ids.size());
  d.segment_length = pool.segment_length;
  const auto num_rows = static_cast<std::int64_t>(pool.segment_starts.size());
  for (std::size_t m = 0; m < labels.size(); ++m) {
    const std::int64_t row = labels.segment[m];
    if (row < 0 || row >= num_rows)
      throw Error(
          msg("label ", m, ": segment row ", row, " is not in the pool's [0, ", num_rows, ")"));
    auto it = index.find(row);
    if (it == index.end()) {
      it = index.emplace(row, static_cast<int>(rows.size())).first;
      rows.push_back(row);
      starts.push_back(pool.segment_starts[row]);
    }
    d.user.push_back(labels.user[m]);
    d.segment.push_back(it->second);
    d.value.push_back(labels.value[m]);
    d.weight.push_back(labels.weight[m]);
  }
  const SprTransitions tr = poolTransitions(pool);
  d.features =
      buildFeatureCache(encoder, tr.states, tr.actions, starts, pool.segment_length).features;
  const int t_len = pool.segment_length;
  d.inputs.resize(pool.obs_dim + pool.act_dim, d.features.cols());
  for (std::size_t j = 0; j < starts.size(); ++j) {
    const auto dst = static_cast<Eigen::Index>(j) * t_len;
    d.inputs.block(0, dst, pool.obs_dim, t_len) = tr.states.middleCols(starts[j], t_len);
    d.inputs.block(pool.obs_dim, dst, pool.act_dim, t_len) =
        tr.actions.middleCols(starts[j], t_len);
  }
  if (pool_rows) *pool_rows = std::move(rows);
  return d;
}

}  // namespace prec::learning
