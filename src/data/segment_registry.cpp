#include "data/segment_registry.h"

#include <limits>

#include "data/h5file.h"
#include "util/error.h"

namespace prec::data {
namespace {

// Dims are small positive ints in the file; anything else is a malformed pool.
std::uint32_t positiveAttr(const H5File& file, const char* name) {
  const std::int64_t v = file.attrInt("/", name);
  if (v <= 0 || v > std::numeric_limits<std::int32_t>::max()) {
    throw Error(msg(file.path(), ": root attribute '", name, "' = ", v, " is not a positive int"));
  }
  return static_cast<std::uint32_t>(v);
}

}  // namespace

SegmentRegistry::SegmentRegistry(std::string env, std::uint32_t obs_dim, std::uint32_t act_dim,
                                 std::uint64_t segment_count, std::uint32_t segment_length,
                                 std::string path)
    : env_(std::move(env)),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      segment_count_(segment_count),
      segment_length_(segment_length),
      path_(std::move(path)) {}

SegmentRegistry SegmentRegistry::fromPoolFile(const std::string& path) {
  const H5File file = H5File::openRead(path);
  const std::string env = file.attrString("/", "env");
  const std::uint32_t obs_dim = positiveAttr(file, "obs_dim");
  const std::uint32_t act_dim = positiveAttr(file, "act_dim");
  const std::uint32_t segment_length = positiveAttr(file, "segment_length");
  const std::vector<std::size_t> dims = file.dims("segments/start");
  if (dims.size() != 1) {
    throw Error(msg(path, ": key 'segments/start' has rank ", dims.size(), ", expected 1"));
  }
  return SegmentRegistry(env, obs_dim, act_dim, dims[0], segment_length, path);
}

std::optional<std::uint64_t> SegmentRegistry::row(const std::string& segment_id) const {
  // Canonical decimal only, so "7", "07" and "+7" cannot become three labels on one segment.
  constexpr std::size_t kMaxDigits = 18;  // fits std::uint64_t without overflow
  if (segment_id.empty() || segment_id.size() > kMaxDigits) return std::nullopt;
  if (segment_id.size() > 1 && segment_id[0] == '0') return std::nullopt;
  std::uint64_t v = 0;
  for (char c : segment_id) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v >= segment_count_) return std::nullopt;
  return v;
}

}  // namespace prec::data
