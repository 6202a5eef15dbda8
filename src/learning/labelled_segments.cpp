#include "learning/labelled_segments.h"

#include "util/error.h"

namespace prec::learning {

void validate(const LabelledSegments& data) {
  const std::size_t l = data.value.size();
  if (data.user.size() != l || data.segment.size() != l || data.weight.size() != l)
    throw Error(msg("labelled segments: ", l, " values but ", data.user.size(), " users, ",
                    data.segment.size(), " segments, ", data.weight.size(), " weights"));
  if (data.segment_length <= 0)
    throw Error(msg("labelled segments: segment_length ", data.segment_length, " is not > 0"));
  if (data.features.cols() % data.segment_length != 0)
    throw Error(msg("labelled segments: ", data.features.cols(),
                    " feature columns is not a multiple of segment_length ", data.segment_length));
  if (data.inputs.size() > 0 && data.inputs.cols() != data.features.cols())
    throw Error(msg("labelled segments: ", data.inputs.cols(), " input columns but ",
                    data.features.cols(), " feature columns"));
  const int s = data.numSegments();
  for (std::size_t i = 0; i < l; ++i) {
    if (data.user[i] < 0 || data.user[i] >= data.num_users)
      throw Error(
          msg("label ", i, ": user ", data.user[i], " is not in [0, ", data.num_users, ")"));
    if (data.segment[i] < 0 || data.segment[i] >= s)
      throw Error(msg("label ", i, ": segment ", data.segment[i], " is not in [0, ", s, ")"));
    const float v = data.value[i];
    if (v != 0.0f && v != 0.5f && v != 1.0f)
      throw Error(msg("label ", i, ": value ", v, " is not one of 0, 0.5, 1"));
    if (!(data.weight[i] >= 0.0f))
      throw Error(msg("label ", i, ": weight ", data.weight[i], " is negative"));
  }
}

std::vector<std::vector<int>> labelsByUser(const LabelledSegments& data) {
  std::vector<std::vector<int>> out(data.num_users);
  for (int m = 0; m < data.numLabels(); ++m) out[data.user[m]].push_back(m);
  return out;
}

Eigen::MatrixXd segmentMeanFeatures(const LabelledSegments& data) {
  return segmentMeans(data.features, data.segment_length);
}

Eigen::MatrixXd segmentMeans(const nn::Matrix& per_step, int segment_length) {
  const int t = segment_length;
  const auto s = static_cast<int>(t > 0 ? per_step.cols() / t : 0);
  Eigen::MatrixXd out(s, per_step.rows());
  for (int j = 0; j < s; ++j)
    out.row(j) = per_step.middleCols(static_cast<Eigen::Index>(j) * t, t)
                     .cast<double>()
                     .rowwise()
                     .mean()
                     .transpose();
  return out;
}

}  // namespace prec::learning
