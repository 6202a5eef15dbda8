#pragma once
// The scripted labeler: s_i(tau) = w_i . phi_e(tau), y = 1[s > eta].
#include <Eigen/Core>

namespace prec::users {

inline double score(const Eigen::Vector3d& w, const Eigen::Vector3d& phi) {
  return w.dot(phi);
}
// Strictly greater: a score exactly at eta is a bad label, as y = 1[s > eta] says.
inline float cleanLabel(double s, double eta) {
  return s > eta ? 1.0f : 0.0f;
}

}  // namespace prec::users
