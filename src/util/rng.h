#pragma once
// The one seeded 64-bit generator of PREC and the seed derivation built on it. SplitMix64
// (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014) is
// tiny and fast: the dropout masks draw four 16-bit uniforms per call, where std::mt19937_64
// is ~5x slower per bit. Every module uses this header (nn re-exports it as nn::SplitMix64 and
// nn::deriveSeed), so there is one copy of the constants.
#include <cstdint>

namespace prec {

class SplitMix64 {
 public:
  static constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ULL;  // the state increment

  explicit SplitMix64(std::uint64_t seed = 0) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += kGamma);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  void seed(std::uint64_t s) { state_ = s; }
  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

// Draw n (0, 1, ...) of SplitMix64(seed), computed directly (the state after n draws is
// seed + n * kGamma).
inline std::uint64_t splitMix64Draw(std::uint64_t seed, std::uint64_t n) {
  return SplitMix64(seed + n * SplitMix64::kGamma).next();
}

// Derives an independent stream seed from (seed, stream id), e.g. one per ensemble member.
// Callers name their stream ids (constexpr std::uint64_t kStream...).
inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  return SplitMix64(seed ^ (0xD1B54A32D192ED03ULL * (stream + 1))).next();
}

}  // namespace prec
