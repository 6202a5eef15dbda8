#pragma once
// The policy server's assignment table: which cluster serves each user, with the user's
// responsibilities when known, and the 2-D layout of users for the cluster map.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace prec::deploy {

struct UserEntry {
  int cluster = 0;
  Eigen::VectorXd gamma;  // k responsibilities; one-hot when only the cluster is known
};

struct MapPoint {
  std::string user_id;
  int cluster = 0;
  double x = 0, y = 0;
};

class UserTable {
 public:
  // Starts over with `k` clusters and the users a bundle's manifest lists (user, cluster).
  void reset(int k, const std::vector<std::pair<std::string, int>>& users);
  int numClusters() const { return k_; }

  // Throws prec::Error naming the field: a cluster outside [0, k), gamma of the wrong size.
  void set(const std::string& user_id, int cluster, const Eigen::VectorXd& gamma);
  // A learner's table: user_ids[i] in clusters[i], responsibilities N*k row-major (or empty).
  // Checked whole before anything changes; errors name the field and the value.
  void apply(int k, const std::vector<std::string>& user_ids, const std::vector<unsigned>& clusters,
             const std::vector<float>& responsibilities);

  const UserEntry* find(const std::string& user_id) const;
  const std::map<std::string, UserEntry>& entries() const { return users_; }

  // Users on the preference simplex when `weights` (user -> 3 weights) covers them all, else on
  // embedUsers of their log responsibilities. Sorted by user id.
  std::vector<MapPoint> layout(const std::map<std::string, Eigen::Vector3d>& weights) const;

 private:
  int k_ = 0;
  std::map<std::string, UserEntry> users_;
};

}  // namespace prec::deploy
