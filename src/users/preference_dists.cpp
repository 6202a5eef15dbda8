#include "users/preference_dists.h"

#include <cmath>
#include <random>

#include <yaml-cpp/yaml.h>

#include "util/error.h"

namespace prec::users {
namespace {

Eigen::Vector3d dirichlet(const Eigen::Vector3d& alpha, std::mt19937_64& rng) {
  Eigen::Vector3d g;
  for (int c = 0; c < 3; ++c) g[c] = std::gamma_distribution<double>(alpha[c], 1.0)(rng);
  return g / g.sum();
}

std::vector<Eigen::Vector3d> readCentres(const YAML::Node& n, const std::string& key,
                                         std::size_t groups) {
  if (!n || !n.IsSequence() || n.size() != groups)
    throw Error(msg("preferences.", key, " must list ", groups, " centres"));
  std::vector<Eigen::Vector3d> out;
  for (std::size_t g = 0; g < groups; ++g) {
    const auto v = n[g].as<std::vector<double>>();
    if (v.size() != 3)
      throw Error(msg("preferences.", key, "[", g, "] has ", v.size(), " entries"));
    Eigen::Vector3d c(v[0], v[1], v[2]);
    if (c.minCoeff() <= 0 || std::abs(c.sum() - 1) > 1e-6)
      throw Error(
          msg("preferences.", key, "[", g, "] (sum ", c.sum(), ") is not in the open 2-simplex"));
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

PreferenceParams loadPreferenceParams(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    throw Error(msg("preferences: cannot read ", yaml_path, ": ", e.what()));
  }
  const YAML::Node n = root["preferences"];
  if (!n) throw Error(msg(yaml_path, " has no preferences: section"));
  PreferenceParams p;
  p.two_groups = readCentres(n["two_groups"], "two_groups", 2);
  p.three_groups = readCentres(n["three_groups"], "three_groups", 3);
  p.concentration = n["concentration"].as<double>(p.concentration);
  p.edge_width = n["edge_width"].as<double>(p.edge_width);
  if (!(p.concentration > 0))
    throw Error(msg("preferences.concentration ", p.concentration, " must be > 0"));
  if (!(p.edge_width >= 0 && p.edge_width < 1))
    throw Error(msg("preferences.edge_width ", p.edge_width, " is not in [0, 1)"));
  return p;
}

Eigen::MatrixXd samplePreferences(const std::string& dist, int users, std::uint64_t seed,
                                  const PreferenceParams& p) {
  if (users < 1) throw Error(msg("users ", users, " must be at least 1"));
  std::mt19937_64 rng(seed);
  if (dist == "two_groups") return groups(p.two_groups, users, p.concentration, rng);
  if (dist == "three_groups") return groups(p.three_groups, users, p.concentration, rng);
  if (dist == "edge") return edge(users, p.edge_width, rng);
  if (dist == "random") return groups({Eigen::Vector3d(1, 1, 1)}, users, 1.0, rng);
  throw Error(msg("dist '", dist, "' is not one of two_groups, three_groups, edge, random"));
}

}  // namespace prec::users
