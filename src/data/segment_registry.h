#pragma once
// The registered segment pool: which segment ids exist and the env's dims. Segment j of a pool
// file has the id "<j>" (its row in segments/start, docs/data-formats.md).
#include <cstdint>
#include <optional>
#include <string>

namespace prec::data {

class SegmentRegistry {
 public:
  SegmentRegistry(std::string env, std::uint32_t obs_dim, std::uint32_t act_dim,
                  std::uint64_t segment_count, std::uint32_t segment_length, std::string path = "");
  // Reads the root attrs env/obs_dim/act_dim/segment_length and the length of segments/start.
  // Throws prec::Error naming the file and key when one is missing or malformed.
  static SegmentRegistry fromPoolFile(const std::string& path);

  // The pool row of a canonical id ("0", "17"; no sign, no leading zeros), if registered.
  std::optional<std::uint64_t> row(const std::string& segment_id) const;
  bool known(const std::string& segment_id) const { return row(segment_id).has_value(); }

  const std::string& env() const { return env_; }
  std::uint32_t obsDim() const { return obs_dim_; }
  std::uint32_t actDim() const { return act_dim_; }
  std::uint64_t segmentCount() const { return segment_count_; }
  std::uint32_t segmentLength() const { return segment_length_; }
  const std::string& path() const { return path_; }

 private:
  std::string env_;
  std::uint32_t obs_dim_;
  std::uint32_t act_dim_;
  std::uint64_t segment_count_;
  std::uint32_t segment_length_;
  std::string path_;
};

}  // namespace prec::data
