#pragma once
// The trajectory pool in memory, and its HDF5 file (docs/data-formats.md, docs/pools.md):
// D4RL's keys at the root, plus the episode index (start, length, tier, return), the
// 50-step segment index that never crosses an episode end, and metadata attributes.
// Transitions are stored row-major as float32, like the file, so a segment can be viewed
// in place (users::SegmentView) without copying.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace prec::data {

enum class Tier : std::uint8_t { kRandom = 0, kMedium = 1, kExpert = 2, kUnknown = 255 };
const char* tierName(Tier t);             // "random" | "medium" | "expert" | "unknown"
Tier parseTier(const std::string& name);  // throws prec::Error naming the value

struct Episode {
  std::int64_t start = 0;
  std::int64_t length = 0;
  Tier tier = Tier::kUnknown;
  double ret = 0;  // undiscounted sum of rewards
};

struct Pool {
  std::string env;
  int obs_dim = 0;
  int act_dim = 0;
  int nq = 0;  // 0 when the source had no infos/qpos (imports)
  int nv = 0;
  int segment_length = 50;
  std::uint64_t seed = 0;
  std::string generator = "{}";  // JSON of the generator settings
  std::string code_version;

  std::vector<float> observations;       // N x obs_dim
  std::vector<float> actions;            // N x act_dim
  std::vector<float> rewards;            // N
  std::vector<std::uint8_t> terminals;   // N
  std::vector<std::uint8_t> timeouts;    // N
  std::vector<float> next_observations;  // N x obs_dim
  std::vector<double> qpos;              // N x nq (state before the transition)
  std::vector<double> qvel;              // N x nv
  std::vector<Episode> episodes;
  std::vector<std::int64_t> segment_starts;  // first transition of each segment

  std::size_t size() const { return rewards.size(); }
  const float* obs(std::size_t i) const { return observations.data() + i * obs_dim; }
  const float* act(std::size_t i) const { return actions.data() + i * act_dim; }

  // Appends every transition of `other` (same env, dims and segment_length) with its
  // episodes, then rebuilds the segment index. Used to merge per-tier generation results.
  void append(const Pool& other);
  // Non-overlapping segment_length windows inside each episode; a tail shorter than
  // segment_length is dropped, so no segment crosses an episode end.
  void rebuildSegments();
  // Throws prec::Error naming the field when sizes, episode index or segments disagree.
  void validate() const;
};

// Episodes recovered from D4RL-style flags: an episode ends after a transition whose
// terminal or timeout flag is set, and at the end of the data. Returns are summed rewards.
std::vector<Episode> episodesFromFlags(const std::vector<float>& rewards,
                                       const std::vector<std::uint8_t>& terminals,
                                       const std::vector<std::uint8_t>& timeouts, Tier tier);

// "git describe --always --dirty" of the source tree when the library was built (stamped at
// build time), or "unknown" when it was built outside a checkout.
std::string codeVersion();

// The pools one after another (Pool::append), as one pool: the first's seed and code version,
// and a generator JSON {"merged": [each part's generator, with its "source" name]}. `sources`
// names each part (e.g. its file) and must be as long as `parts`. Throws prec::Error naming the
// part whose env, dims or segment_length differ from the first's, or when parts is empty.
Pool mergePools(const std::vector<Pool>& parts, const std::vector<std::string>& sources);

// The episodes of `pool` whose tier is in `tiers`, in their order, with their transitions, as a
// pool of its own (segments rebuilt; generator {"tiers": [...], "of": the pool's generator}).
// Throws prec::Error when no episode is of those tiers.
Pool selectTiers(const Pool& pool, const std::vector<Tier>& tiers);

void savePool(const Pool& pool, const std::string& path, int gzip = 4);
// Checks every key, shape and the episode/segment index; errors name the file and key.
Pool loadPool(const std::string& path);

}  // namespace prec::data
