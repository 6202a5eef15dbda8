#include "data/label_io.h"

#include <cmath>

#include "data/h5file.h"
#include "util/error.h"

namespace prec::data {
namespace {

constexpr int kNoiseTypes = 6;

void checkLength(const char* key, std::size_t got, std::size_t want) {
  if (got != want)
    throw Error(msg("label file: ", key, " has ", got, " entries, labels/value has ", want));
}

void writeMeta(H5File& f, const LabelMeta& m) {
  f.setAttr("/", "env", m.env);
  f.setAttr("/", "dist", m.dist);
  f.setAttr("/", "noise_level", static_cast<std::int64_t>(m.noise_level));
  f.setAttr("/", "seed", m.seed);
  f.setAttr("/", "pool", m.pool);
  f.setAttr("/", "segment_length", static_cast<std::int64_t>(m.segment_length));
}

LabelMeta readMeta(const H5File& f) {
  LabelMeta m;
  m.env = f.attrString("/", "env");
  if (f.hasAttr("/", "dist")) m.dist = f.attrString("/", "dist");
  if (f.hasAttr("/", "noise_level"))
    m.noise_level = static_cast<int>(f.attrInt("/", "noise_level"));
  if (f.hasAttr("/", "seed")) m.seed = f.attrUint("/", "seed");
  if (f.hasAttr("/", "pool")) m.pool = f.attrString("/", "pool");
  if (f.hasAttr("/", "segment_length"))
    m.segment_length = static_cast<int>(f.attrInt("/", "segment_length"));
  return m;
}

void writeLabelGroups(H5File& f, const LabelSet& l) {
  writeMeta(f, l.meta);
  f.writeStrings("users/ids", l.user_ids);
  f.write("labels/user", l.user);
  f.write("labels/segment", l.segment);
  f.write("labels/value", l.value);
  f.write("labels/weight", l.weight);
}

}  // namespace

const char* noiseTypeName(NoiseType t) {
  switch (t) {
    case NoiseType::kNone:
      return "none";
    case NoiseType::kStochastic:
      return "stochastic";
    case NoiseType::kMyopic:
      return "myopic";
    case NoiseType::kMistake:
      return "mistake";
    case NoiseType::kSkip:
      return "skip";
    case NoiseType::kEqual:
      return "equal";
  }
  return "unknown";
}

void validate(const LabelSet& l) {
  const std::size_t n = l.value.size();
  checkLength("labels/user", l.user.size(), n);
  checkLength("labels/segment", l.segment.size(), n);
  checkLength("labels/weight", l.weight.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const float v = l.value[i];
    if (!(v == 0.0f || v == 0.5f || v == 1.0f))
      throw Error(msg("label ", i, ": value ", v, " is not one of 0, 0.5, 1"));
    if (!(l.weight[i] == 0.0f || l.weight[i] == 1.0f))
      throw Error(msg("label ", i, ": weight ", l.weight[i], " is not one of 0, 1"));
    if (l.user[i] < 0 || static_cast<std::size_t>(l.user[i]) >= l.user_ids.size())
      throw Error(msg("label ", i, ": user ", l.user[i], " is not a row of users/ids (",
                      l.user_ids.size(), " users)"));
    if (l.segment[i] < 0) throw Error(msg("label ", i, ": segment ", l.segment[i], " is negative"));
  }
}

void validate(const GroundTruth& g, const LabelSet& l) {
  if (static_cast<std::size_t>(g.w.rows()) != l.user_ids.size() || g.w.cols() != 3)
    throw Error(msg("ground_truth/w is ", g.w.rows(), " x ", g.w.cols(), ", expected ",
                    l.user_ids.size(), " x 3"));
  checkLength("ground_truth/clean_value", g.clean_value.size(), l.size());
  checkLength("ground_truth/noise_type", g.noise_type.size(), l.size());
  for (Eigen::Index i = 0; i < g.w.rows(); ++i) {
    const double sum = g.w.row(i).sum();
    if (g.w.row(i).minCoeff() < 0 || std::abs(sum - 1.0) > 1e-6)
      throw Error(msg("ground_truth/w row ", i, " (sum ", sum, ") is not on the 2-simplex"));
  }
}

void saveLabels(const std::string& path, const LabelSet& labels) {
  validate(labels);
  H5File f = H5File::create(path);
  writeLabelGroups(f, labels);
}

void saveLabels(const std::string& path, const LabelSet& labels, const GroundTruth& truth) {
  validate(labels);
  validate(truth, labels);
  H5File f = H5File::create(path);
  writeLabelGroups(f, labels);
  const std::size_t n = truth.w.rows();
  std::vector<double> w(n * 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) w[i * 3 + c] = truth.w(i, c);
  f.write("ground_truth/w", w, {n, 3});
  f.write("ground_truth/clean_value", truth.clean_value);
  std::vector<std::uint8_t> types(truth.noise_type.size());
  for (std::size_t i = 0; i < types.size(); ++i)
    types[i] = static_cast<std::uint8_t>(truth.noise_type[i]);
  f.write("ground_truth/noise_type", types);
}

LabelSet loadLabels(const std::string& path) {
  const H5File f = H5File::openRead(path);
  LabelSet l;
  l.meta = readMeta(f);
  l.user_ids = f.readStrings("users/ids");
  l.value = f.read1d<float>("labels/value");
  const long long n = static_cast<long long>(l.value.size());
  l.user = f.read1d<std::int32_t>("labels/user", n);
  l.segment = f.read1d<std::int64_t>("labels/segment", n);
  l.weight = f.read1d<float>("labels/weight", n);
  validate(l);
  return l;
}

bool hasGroundTruth(const std::string& path) {
  return H5File::openRead(path).exists("ground_truth");
}

GroundTruth loadGroundTruth(const std::string& path) {
  const H5File f = H5File::openRead(path);
  if (!f.exists("ground_truth"))
    throw Error(msg(path, ": no ground_truth/ group (labels from real users have none)"));
  GroundTruth g;
  const Array<double> w = f.read<double>("ground_truth/w", 2);
  if (w.cols() != 3) throw Error(msg(path, ": ground_truth/w has ", w.cols(), " columns, not 3"));
  g.w.resize(w.rows(), 3);
  for (std::size_t i = 0; i < w.rows(); ++i)
    for (int c = 0; c < 3; ++c) g.w(i, c) = w.values[i * 3 + c];
  g.clean_value = f.read1d<float>("ground_truth/clean_value");
  const auto types = f.read1d<std::uint8_t>("ground_truth/noise_type", g.clean_value.size());
  g.noise_type.reserve(types.size());
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (types[i] >= kNoiseTypes)
      throw Error(msg("label ", i, ": ground_truth/noise_type ", int(types[i]), " is not 0..5"));
    g.noise_type.push_back(static_cast<NoiseType>(types[i]));
  }
  return g;
}

}  // namespace prec::data
