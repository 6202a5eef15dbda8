#pragma once
// Seeded orthogonal initialisation (Saxe et al.): W = gain · Q, with Q the orthonormal factor
// of a Gaussian matrix, sign-corrected so the draw is uniform over orthogonal matrices.
// For a non-square W the rows (out < in) or columns (out > in) are orthonormal.
#include <random>

#include "nn/types.h"

namespace prec::nn {

template <typename S>
void orthogonalInit(RefT<S> W, double gain, std::mt19937_64& rng);

}  // namespace prec::nn
