#pragma once
// Matrix conventions of the nn module: column-major, one column = one sample, so a layer
// is one GEMM (W · X) over the whole batch. Everything is templated on the scalar so the
// tests can run the same code in double precision; production code uses float.
// clang-format off
#include "util/eigen_warnings.h"  // before any Eigen header
// clang-format on
#include <Eigen/Core>
#include <cstdint>

namespace prec::nn {

using Index = Eigen::Index;

template <typename S>
using MatrixT = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using VectorT = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using ConstRefT = Eigen::Ref<const MatrixT<S>>;
template <typename S>
using RefT = Eigen::Ref<MatrixT<S>>;
template <typename S>
using ConstVecRefT = Eigen::Ref<const VectorT<S>>;
template <typename S>
using VecRefT = Eigen::Ref<VectorT<S>>;

using Matrix = MatrixT<float>;
using Vector = VectorT<float>;
using ConstRef = ConstRefT<float>;
using Ref = RefT<float>;

}  // namespace prec::nn
