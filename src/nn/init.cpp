#include "nn/init.h"

#include <Eigen/QR>

namespace prec::nn {

template <typename S>
void orthogonalInit(RefT<S> W, double gain, std::mt19937_64& rng) {
  const Index rows = W.rows(), cols = W.cols();
  const bool tall = rows >= cols;
  // QR of a tall Gaussian matrix (transposed when W is wide), in double for accuracy.
  const Index m = tall ? rows : cols, n = tall ? cols : rows;
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A(m, n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < m; ++i) A(i, j) = normal(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, n);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(n).template triangularView<Eigen::Upper>();
  for (Index k = 0; k < n; ++k)
    if (R(k, k) < 0) Q.col(k) = -Q.col(k);
  if (tall)
    W = (gain * Q).cast<S>();
  else
    W = (gain * Q.transpose()).cast<S>();
}

template void orthogonalInit<float>(RefT<float>, double, std::mt19937_64&);
template void orthogonalInit<double>(RefT<double>, double, std::mt19937_64&);

}  // namespace prec::nn
