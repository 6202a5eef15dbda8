#include "learning/spr_features.h"

#include <algorithm>

#include "util/error.h"

namespace prec::learning {

FeatureCache buildFeatureCache(Encoder& encoder, const nn::ConstRef& states,
                               const nn::ConstRef& actions,
                               const std::vector<std::int64_t>& segmentStarts, int T) {
  if (T <= 0) throw Error(msg("segment_length: value ", T, " is not > 0"));
  const nn::Index n = states.cols();
  for (std::size_t s = 0; s < segmentStarts.size(); ++s)
    if (segmentStarts[s] < 0 || segmentStarts[s] + T > n)
      throw Error(msg("segment ", s, ": start ", segmentStarts[s], " + T ", T, " exceeds the ", n,
                      " transitions"));
  FeatureCache cache;
  cache.segmentLength = T;
  cache.segmentStarts = segmentStarts;
  const nn::Index S = static_cast<nn::Index>(segmentStarts.size());
  cache.features.resize(encoder.latentDim(), S * T);
  // Gather whole segments into chunks of ~4k columns so each encode call is one large GEMM.
  const nn::Index perChunk = std::max<nn::Index>(1, 4096 / T);
  nn::Matrix s(states.rows(), perChunk * T), a(actions.rows(), perChunk * T);
  for (nn::Index first = 0; first < S; first += perChunk) {
    const nn::Index count = std::min(perChunk, S - first);
    for (nn::Index j = 0; j < count; ++j) {
      s.middleCols(j * T, T) = states.middleCols(segmentStarts[first + j], T);
      a.middleCols(j * T, T) = actions.middleCols(segmentStarts[first + j], T);
    }
    encoder.encode(s.leftCols(count * T), a.leftCols(count * T),
                   cache.features.middleCols(first * T, count * T));
  }
  return cache;
}

}  // namespace prec::learning
