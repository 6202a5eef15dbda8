#include "deploy/user_table.h"

#include <cmath>

#include "deploy/assignment.h"
#include "util/error.h"

namespace prec::deploy {

namespace {

// Responsibilities below this are treated as this when taking logs for the embedding, so a
// one-hot row stays finite.
constexpr double kGammaFloor = 1e-6;

Eigen::VectorXd oneHot(int k, int cluster) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
  g[cluster] = 1.0;
  return g;
}

}  // namespace

void UserTable::reset(int k, const std::vector<std::pair<std::string, int>>& users) {
  if (k < 1) throw Error(msg("user table: k: ", k, " is not >= 1"));
  k_ = k;
  users_.clear();
  for (const auto& [user, cluster] : users) set(user, cluster, oneHot(k, cluster));
}

void UserTable::set(const std::string& user_id, int cluster, const Eigen::VectorXd& gamma) {
  if (cluster < 0 || cluster >= k_)
    throw Error(msg("cluster of ", user_id, ": ", cluster, " is not in [0, ", k_, ")"));
  if (gamma.size() != k_)
    throw Error(msg("responsibilities of ", user_id, ": ", gamma.size(), " values, k is ", k_));
  users_[user_id] = UserEntry{cluster, gamma};
}

void UserTable::apply(int k, const std::vector<std::string>& user_ids,
                      const std::vector<unsigned>& clusters,
                      const std::vector<float>& responsibilities) {
  if (k != k_) throw Error(msg("cluster_assignment.k: ", k, " is not the bundle's k ", k_));
  if (clusters.size() != user_ids.size())
    throw Error(msg("cluster_assignment.clusters: ", clusters.size(), " values for ",
                    user_ids.size(), " user_ids"));
  const bool has_gamma = !responsibilities.empty();
  if (has_gamma && responsibilities.size() != user_ids.size() * static_cast<std::size_t>(k))
    throw Error(msg("cluster_assignment.responsibilities: ", responsibilities.size(),
                    " values, need ", user_ids.size(), " x ", k));
  for (std::size_t i = 0; i < clusters.size(); ++i)
    if (clusters[i] >= static_cast<unsigned>(k))
      throw Error(
          msg("cluster_assignment.clusters[", i, "]: ", clusters[i], " is not in [0, ", k, ")"));
  for (std::size_t i = 0; i < user_ids.size(); ++i) {
    Eigen::VectorXd g = oneHot(k, static_cast<int>(clusters[i]));
    if (has_gamma)
      for (int c = 0; c < k; ++c) g[c] = responsibilities[i * k + c];
    set(user_ids[i], static_cast<int>(clusters[i]), g);
  }
}

const UserEntry* UserTable::find(const std::string& user_id) const {
  auto it = users_.find(user_id);
  return it == users_.end() ? nullptr : &it->second;
}

std::vector<MapPoint> UserTable::layout(
    const std::map<std::string, Eigen::Vector3d>& weights) const {
  std::vector<MapPoint> out;
  bool on_simplex = !users_.empty();
  for (const auto& [user, e] : users_) {
    out.push_back({user, e.cluster, 0, 0});
    if (!weights.count(user)) on_simplex = false;
  }
  if (on_simplex) {
    for (MapPoint& p : out) {
      const Eigen::Vector3d& w = weights.at(p.user_id);
      const Eigen::Vector2d xy = simplexPoint(w[0], w[1], w[2]);
      p.x = xy[0];
      p.y = xy[1];
    }
    return out;
  }
  if (out.empty()) return out;
  Eigen::MatrixXd log_gamma(static_cast<Eigen::Index>(out.size()), k_);
  Eigen::Index i = 0;
  for (const auto& [user, e] : users_) {
    for (int c = 0; c < k_; ++c) log_gamma(i, c) = std::log(std::max(e.gamma[c], kGammaFloor));
    ++i;
  }
  const Eigen::MatrixXd xy = embedUsers(log_gamma);
  for (std::size_t n = 0; n < out.size(); ++n) {
    out[n].x = xy(static_cast<Eigen::Index>(n), 0);
    out[n].y = xy(static_cast<Eigen::Index>(n), 1);
  }
  return out;
}

}  // namespace prec::deploy
