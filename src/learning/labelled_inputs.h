#pragma once
// From labels to the learner's input: every distinct labelled pool segment once, with its
// frozen SPR features (and its raw per-step (s, a)), and the labels pointing at them. Shared by the
// pipeline and the clustering experiment, so both see the same segments in the same order.
#include <cstdint>
#include <vector>

#include "data/label_io.h"
#include "data/pool.h"
#include "learning/labelled_segments.h"
#include "learning/spr.h"

namespace prec::learning {

// labels.segment holds rows of pool.segment_starts. `pool_rows` (optional) receives, per
// distinct segment in the order of the result's features, its pool segment row. Throws
// prec::Error naming the label and the row when a row is not in the pool.
LabelledSegments labelledSegmentsFrom(const data::LabelSet& labels, const data::Pool& pool,
                                      Encoder& encoder,
                                      std::vector<std::int64_t>* pool_rows = nullptr);

}  // namespace prec::learning
