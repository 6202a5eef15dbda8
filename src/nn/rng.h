#pragma once
// SplitMix64: a tiny, fast generator for the dropout masks (one 64-bit draw gives four
// 16-bit uniforms). It is seeded explicitly like every other random draw in PREC; the
// std::mt19937_64 used elsewhere is ~5x slower per bit, which shows at 256x1024 masks.
#include <cstdint>

namespace prec::nn {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed = 0) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  void seed(std::uint64_t s) { state_ = s; }
  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

// Derives an independent stream seed from (seed, stream id), e.g. one per ensemble member.
inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  SplitMix64 g(seed ^ (0xD1B54A32D192ED03ULL * (stream + 1)));
  return g.next();
}

}  // namespace prec::nn
