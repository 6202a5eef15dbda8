#pragma once
// The generator of the dropout masks and the seed derivation, under nn:: (util/rng.h holds
// the one implementation; modules without nn include that directly).
#include "util/rng.h"

namespace prec::nn {

using prec::deriveSeed;
using prec::SplitMix64;

}  // namespace prec::nn
