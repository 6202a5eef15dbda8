#pragma once
// Finite-difference gradient check, for tests of anything built on nn (layers, losses, heads).
// Run it in double precision: central differences with h = 1e-6 then agree with a correct
// analytic gradient to ~1e-8 relative, while any real bug shows up as O(1).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace prec::nn {

struct GradCheckResult {
  double maxRelError = 0;  // max_i |a_i - n_i| / max(|a_i| + |n_i|, 1e-8)
  double maxAbsError = 0;
  Eigen::Index worst = -1;
};

// f(theta) returns the scalar loss; theta is perturbed in place and restored.
template <typename F>
GradCheckResult checkGradient(F&& f, Eigen::VectorXd& theta, const Eigen::VectorXd& analytic,
                              double h = 1e-6) {
  GradCheckResult r;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const double keep = theta[i];
    theta[i] = keep + h;
    const double up = f(theta);
    theta[i] = keep - h;
    const double down = f(theta);
    theta[i] = keep;
    const double numeric = (up - down) / (2 * h);
    const double abs = std::abs(numeric - analytic[i]);
    const double rel = abs / std::max(std::abs(numeric) + std::abs(analytic[i]), 1e-8);
    r.maxAbsError = std::max(r.maxAbsError, abs);
    if (rel > r.maxRelError) {
      r.maxRelError = rel;
      r.worst = i;
    }
  }
  return r;
}

}  // namespace prec::nn
