#pragma once
// The feature cache: the frozen encoder runs once over every transition of the given
// segments, and the EM reads features from here ever after. Column s*T + t holds step t of
// segments[s] (latent x (S*T), nn's column-per-sample layout, as LabelledSegments wants).
// Pass each distinct segment once: labels of many users share a pool segment, so the cache
// is bounded by the pool (100k transitions x 128 floats = 51 MB), not by the label count.
#include <cstdint>
#include <vector>

#include "learning/spr.h"

namespace prec::learning {

struct FeatureCache {
  int segmentLength = 0;
  std::vector<std::int64_t> segmentStarts;  // first transition of each cached segment
  nn::Matrix features;                      // latent x (S * T)
  std::size_t bytes() const { return sizeof(float) * std::size_t(features.size()); }
  int numSegments() const { return static_cast<int>(segmentStarts.size()); }
};

// states obs x N and actions act x N (e.g. poolTransitions(pool)); every segment must lie in
// [0, N - T]. Errors name the segment and its start.
FeatureCache buildFeatureCache(Encoder& encoder, const nn::ConstRef& states,
                               const nn::ConstRef& actions,
                               const std::vector<std::int64_t>& segmentStarts, int T);

}  // namespace prec::learning
