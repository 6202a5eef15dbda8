#pragma once
// Preference distributions on the 2-simplex: every user's ground-truth weight w_i.
//   two_groups, three_groups: users split evenly (user i in group i mod G) around group
//     centres, each w_i ~ Dirichlet(concentration * centre).
//   edge:   near the simplex's edges: a random edge (a, b), w = (1 - e) (t e_a + (1 - t) e_b) +
//           e e_c with t ~ U(0, 1) and e ~ U(0, edge_width).
//   random: uniform on the simplex, Dirichlet(1, 1, 1).
// Parameters come from config/users.yaml (preferences:); every draw takes the given seed.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "util/config.h"

namespace prec::users {

// The preferences: section of config/users.yaml.
struct PreferencesConfig {
  std::vector<Eigen::Vector3d> two_groups;  // group centres, on the simplex
  std::vector<Eigen::Vector3d> three_groups;
  double concentration = 0;  // Dirichlet concentration around a centre
  double edge_width = 0;     // max weight of the third feature for edge
};

const std::vector<std::string>& distNames();  // two_groups three_groups edge random

// Throws prec::Error naming the key and the file when one is missing or malformed.
PreferencesConfig preferencesConfigFrom(const ConfigSection& section);

// N x 3, each row on the simplex. Throws prec::Error naming the value for an unknown dist.
Eigen::MatrixXd samplePreferences(const std::string& dist, int users, std::uint64_t seed,
                                  const PreferencesConfig& p);

}  // namespace prec::users
