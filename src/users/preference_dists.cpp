#include "users/preference_dists.h"

#include <cmath>
#include <random>

#include "util/error.h"

namespace prec::users {
namespace {

Eigen::Vector3d dirichlet(const Eigen::Vector3d& alpha, std::mt19937_64& rng) {
  Eigen::Vector3d g;
  for (int c = 0; c < 3; ++c) g[c] = std::gamma_distribution<double>(alpha[c], 1.0)(rng);
  return g / g.sum();
}

std::vector<Eigen::Vector3d> readCentres(const ConfigSection& section, const std::string& key,
                                         std::size_t groups) {
  const auto rows = section.get<std::vector<std::vector<double>>>(key);
  if (rows.size() != groups) section.fail(key, msg("must list ", groups, " centres"));
  std::vector<Eigen::Vector3d> out;
  for (std::size_t g = 0; g < groups; ++g) {
    if (rows[g].size() != 3)
      section.fail(key, msg("[", g, "] has ", rows[g].size(), " entries, not 3"));
    Eigen::Vector3d c(rows[g][0], rows[g][1], rows[g][2]);
    if (c.minCoeff() <= 0 || std::abs(c.sum() - 1) > 1e-6)
      section.fail(key, msg("[", g, "] (sum ", c.sum(), ") is not in the open 2-simplex"));
    out.push_back(c);
  }
  return out;
}

Eigen::MatrixXd groups(const std::vector<Eigen::Vector3d>& centres, int users, double conc,
                       std::mt19937_64& rng) {
  Eigen::MatrixXd w(users, 3);
  for (int i = 0; i < users; ++i)
    w.row(i) = dirichlet(conc * centres[i % centres.size()], rng).transpose();
  return w;
}

Eigen::MatrixXd edge(int users, double width, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, 2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd w(users, 3);
  for (int i = 0; i < users; ++i) {
    const int c = pick(rng);  // the feature the user almost ignores
    const int a = (c + 1) % 3, b = (c + 2) % 3;
    const double t = unit(rng), e = width * unit(rng);
    w(i, a) = (1 - e) * t;
    w(i, b) = (1 - e) * (1 - t);
    w(i, c) = e;
  }
  return w;
}

}  // namespace

const std::vector<std::string>& distNames() {
  static const std::vector<std::string> kNames = {"two_groups", "three_groups", "edge", "random"};
  return kNames;
}

PreferencesConfig preferencesConfigFrom(const ConfigSection& section) {
  PreferencesConfig p;
  p.two_groups = readCentres(section, "two_groups", 2);
  p.three_groups = readCentres(section, "three_groups", 3);
  p.concentration = section.get<double>("concentration");
  p.edge_width = section.get<double>("edge_width");
  section.rejectUnknown();
  if (!(p.concentration > 0)) section.fail("concentration", "must be > 0");
  if (!(p.edge_width >= 0 && p.edge_width < 1)) section.fail("edge_width", "is not in [0, 1)");
  return p;
}

Eigen::MatrixXd samplePreferences(const std::string& dist, int users, std::uint64_t seed,
                                  const PreferencesConfig& p) {
  if (users < 1) throw Error(msg("users ", users, " must be at least 1"));
  std::mt19937_64 rng(seed);
  if (dist == "two_groups") return groups(p.two_groups, users, p.concentration, rng);
  if (dist == "three_groups") return groups(p.three_groups, users, p.concentration, rng);
  if (dist == "edge") return edge(users, p.edge_width, rng);
  if (dist == "random") return groups({Eigen::Vector3d(1, 1, 1)}, users, 1.0, rng);
  throw Error(msg("dist '", dist, "' is not one of two_groups, three_groups, edge, random"));
}

}  // namespace prec::users
