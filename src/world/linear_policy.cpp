#include "world/linear_policy.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "util/error.h"

namespace prec::world {

void LinearPolicy::act(const double* obs, double* u) const {
  const int n = obsDim();
  for (int j = 0; j < actDim(); ++j) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += weights(j, i) * (obs[i] - obs_mean[i]) / obs_std[i];
    u[j] = s;
  }
}

Eigen::VectorXd LinearPolicy::act(const Eigen::VectorXd& obs) const {
  if (obs.size() != obsDim())
    throw Error(
        msg("policy for ", env, ": observation size ", obs.size(), ", expected ", obsDim()));
  Eigen::VectorXd u(actDim());
  act(obs.data(), u.data());
  return u;
}

LinearPolicy zeroPolicy(const std::string& env, int obs_dim, int act_dim) {
  LinearPolicy p;
  p.env = env;
  p.weights = Eigen::MatrixXd::Zero(act_dim, obs_dim);
  p.obs_mean = Eigen::VectorXd::Zero(obs_dim);
  p.obs_std = Eigen::VectorXd::Ones(obs_dim);
  return p;
}

namespace {

void writeList(std::ostream& out, const char* key, const double* v, Eigen::Index n) {
  out << key << ": [";
  for (Eigen::Index i = 0; i < n; ++i) out << (i ? ", " : "") << v[i];
  out << "]\n";
}

std::vector<double> readList(const YAML::Node& root, const std::string& path, const char* key,
                             Eigen::Index expected) {
  const YAML::Node n = root[key];
  if (!n || !n.IsSequence()) throw Error(msg(path, ": field '", key, "' is missing or not a list"));
  if (static_cast<Eigen::Index>(n.size()) != expected)
    throw Error(msg(path, ": field '", key, "' has ", n.size(), " values, expected ", expected));
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double x = 0;
    try {
      x = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw Error(msg(path, ": field '", key, "'[", i, "] is not a number"));
    }
    if (!std::isfinite(x)) throw Error(msg(path, ": field '", key, "'[", i, "] is ", x));
    v.push_back(x);
  }
  return v;
}

int readDim(const YAML::Node& root, const std::string& path, const char* key) {
  int v = 0;
  try {
    v = root[key].as<int>();
  } catch (const YAML::Exception&) {
    throw Error(msg(path, ": field '", key, "' is missing or not an integer"));
  }
  if (v < 1) throw Error(msg(path, ": field '", key, "' is ", v, ", must be >= 1"));
  return v;
}

}  // namespace

void saveLinearPolicy(const LinearPolicy& p, const std::string& path,
                      const std::vector<std::pair<std::string, std::string>>& notes) {
  std::ofstream out(path);
  if (!out) throw Error(msg(path, ": cannot open for writing"));
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "# Linear policy u = weights (obs - mean) / std (src/world/linear_policy.h)\n";
  out << "env: " << p.env << "\nobs_dim: " << p.obsDim() << "\nact_dim: " << p.actDim() << "\n";
  if (!notes.empty()) {
    out << "notes:\n";
    for (const auto& [k, v] : notes) out << "  " << k << ": \"" << v << "\"\n";
  }
  writeList(out, "mean", p.obs_mean.data(), p.obs_mean.size());
  writeList(out, "std", p.obs_std.data(), p.obs_std.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> w = p.weights;
  writeList(out, "weights", w.data(), w.size());
  if (!out) throw Error(msg(path, ": write failed"));
}

LinearPolicy loadLinearPolicy(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(msg(path, ": cannot read policy (", e.what(), ")"));
  }
  LinearPolicy p;
  try {
    p.env = root["env"].as<std::string>();
  } catch (const YAML::Exception&) {
    throw Error(msg(path, ": field 'env' is missing"));
  }
  const int obs = readDim(root, path, "obs_dim"), act = readDim(root, path, "act_dim");
  std::vector<double> mean = readList(root, path, "mean", obs);
  std::vector<double> sd = readList(root, path, "std", obs);
  std::vector<double> w = readList(root, path, "weights", static_cast<Eigen::Index>(obs) * act);
  p.obs_mean = Eigen::Map<Eigen::VectorXd>(mean.data(), obs);
  p.obs_std = Eigen::Map<Eigen::VectorXd>(sd.data(), obs);
  for (int i = 0; i < obs; ++i)
    if (!(p.obs_std[i] > 0))
      throw Error(msg(path, ": field 'std'[", i, "] is ", sd[i], ", must be > 0"));
  p.weights = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      w.data(), act, obs);
  return p;
}

}  // namespace prec::world
