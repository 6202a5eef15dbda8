#pragma once
// The label file of docs/data-formats.md. What learning may read (LabelSet) and what only
// evaluation may read (GroundTruth) are separate types with separate loaders: loadLabels()
// never opens the ground_truth/ group, so a learner holding a LabelSet cannot reach w_i, the
// clean labels or the noise types.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace prec::data {

// Root attributes of a label file.
struct LabelMeta {
  std::string env;          // hopper | walker2d | halfcheetah | ant
  std::string dist;         // preference distribution name ("" for collected labels)
  int noise_level = 0;      // 0, 1 or 2 (0 for collected labels)
  std::uint64_t seed = 0;   // seed the file was made with
  std::string pool;         // path of the pool whose segment rows labels/segment refers to
  int segment_length = 50;  // steps per segment
};

// The learner's view: users, the segment each label refers to, the (noisy) value and weight.
struct LabelSet {
  LabelMeta meta;
  std::vector<std::string> user_ids;  // users/ids
  std::vector<std::int32_t> user;     // labels/user: row in user_ids
  std::vector<std::int64_t> segment;  // labels/segment: segment row in the pool
  std::vector<float> value;           // labels/value: 0, 0.5 or 1
  std::vector<float> weight;          // labels/weight: 0 for a skipped label, else 1

  std::size_t size() const { return value.size(); }
};

// Noise type codes stored in ground_truth/noise_type.
enum class NoiseType : std::uint8_t {
  kNone = 0,
  kStochastic = 1,
  kMyopic = 2,
  kMistake = 3,
  kSkip = 4,
  kEqual = 5
};
const char* noiseTypeName(NoiseType t);

// Evaluation only: never handed to learning.
struct GroundTruth {
  Eigen::MatrixXd w;                  // ground_truth/w: N x 3, rows on the 2-simplex
  std::vector<float> clean_value;     // ground_truth/clean_value: L
  std::vector<NoiseType> noise_type;  // ground_truth/noise_type: L
};

// Throws prec::Error naming the field, index and value when the set is inconsistent
// (length mismatch, user row out of range, value not in {0, 0.5, 1}, weight not in {0, 1}).
void validate(const LabelSet& labels);
void validate(const GroundTruth& truth, const LabelSet& labels);

// Writes the file (overwrites). Without truth, the ground_truth/ group is not written
// (e.g. labels exported by the collector from real users).
void saveLabels(const std::string& path, const LabelSet& labels);
void saveLabels(const std::string& path, const LabelSet& labels, const GroundTruth& truth);

// Reads users/ and labels/ only, validated. Throws prec::Error for a missing key or a bad value.
LabelSet loadLabels(const std::string& path);
// Reads ground_truth/ only (for eval/). Throws prec::Error when the file has none.
GroundTruth loadGroundTruth(const std::string& path);
bool hasGroundTruth(const std::string& path);

}  // namespace prec::data
