#pragma once
// The policy server's ROS shell over prec_core's deploy module: it serves a verified bundle's
// cluster policies to the sim (observation in, action out), assigns users to clusters
// (AssignUser), chooses whose policy drives the sim (SetActiveUser), accepts new bundles from
// `policy_bundle` only when they verify, and draws the users as `cluster_map`. Parameters:
// config/policy_server.yaml. One class serves the `policy_server_node` executable and the
// `prec_server/PolicyServerNodelet` nodelet; in a nodelet manager with the sim, observations and
// actions pass as shared pointers.
#include <diagnostic_updater/diagnostic_updater.h>
#include <prec_msgs/Action.h>
#include <prec_msgs/AssignUser.h>
#include <prec_msgs/ClusterAssignment.h>
#include <prec_msgs/Observation.h>
#include <prec_msgs/PolicyBundle.h>
#include <prec_msgs/SetActiveUser.h>
#include <prec_msgs/UserWeights.h>
#include <prec_ros/inline_callback_queue.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "data/pool.h"
#include "data/segment_registry.h"
#include "deploy/policy_server_config.h"
#include "deploy/served_bundle.h"
#include "deploy/signing.h"
#include "deploy/user_table.h"

namespace prec::server {

// Counts of callback latencies (observation in to action out) under increasing upper edges;
// the last bucket holds everything above the last edge.
class LatencyHistogram {
 public:
  explicit LatencyHistogram(std::vector<double> edges_us);
  void add(double us);
  std::uint64_t count() const { return total_; }
  // The upper edge of the bucket holding quantile q (an upper bound on it); inf above the last.
  double quantileBound(double q) const;
  const std::vector<double>& edges() const { return edges_; }
  const std::vector<std::uint64_t>& counts() const { return counts_; }

 private:
  std::vector<double> edges_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t total_ = 0;
};

class PolicyServer {
 public:
  PolicyServer(ros::NodeHandle nh, ros::NodeHandle pnh, const deploy::PolicyServerConfig& config);
  ~PolicyServer();
  PolicyServer(const PolicyServer&) = delete;
  PolicyServer& operator=(const PolicyServer&) = delete;

 private:
  // Verifies and loads `dir`; on success it becomes the served bundle and is persisted (unless
  // it is the persisted copy). Returns "" or the refusal.
  std::string tryServe(const std::string& dir, bool persist);
  void onObservation(const prec_msgs::Observation::ConstPtr& msg);
  void onBundle(const prec_msgs::PolicyBundle::ConstPtr& msg);
  void onClusterAssignment(const prec_msgs::ClusterAssignment::ConstPtr& msg);
  void onUserWeights(const prec_msgs::UserWeights::ConstPtr& msg);
  bool onAssignUser(prec_msgs::AssignUser::Request& req, prec_msgs::AssignUser::Response& res);
  bool onSetActiveUser(prec_msgs::SetActiveUser::Request& req,
                       prec_msgs::SetActiveUser::Response& res);
  void refuse(const std::string& reason);
  // With mutex_ held: applies the learner's last cluster_assignment if it is of the served run.
  void applyAssignment();
  void resolveActive();  // with mutex_ held: the active user's policy index, or -1
  void publishMap();     // with mutex_ held
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  deploy::PolicyServerConfig config_;
  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater updater_;
  std::vector<deploy::PublicKey> keys_;
  data::Pool pool_;
  std::string pool_sha256_;
  data::SegmentRegistry registry_;

  // Guards everything below: the served bundle and its policies (act() reuses a workspace), the
  // table, the active user and the counters that are not atomic.
  std::mutex mutex_;
  std::shared_ptr<deploy::ServedBundle> bundle_;
  deploy::UserTable table_;
  // The learner's last table: kept, because it may arrive while its bundle is still loading.
  prec_msgs::ClusterAssignment::ConstPtr assignment_;
  std::map<std::string, Eigen::Vector3d> weights_;  // scripted users' ground truth (map only)
  std::string active_user_;
  int active_policy_ = -1;
  LatencyHistogram latency_;
  std::set<std::string> users_served_;  // users assigned through AssignUser
  std::uint64_t refusals_ = 0;
  std::string last_refusal_;
  std::uint64_t rejected_observations_ = 0, idle_observations_ = 0, actions_ = 0;
  std::string last_rejected_observation_;

  ros::Publisher action_pub_, map_pub_;
  ros::Subscriber obs_sub_, bundle_sub_, assignment_sub_, weights_sub_;
  ros::ServiceServer assign_srv_, active_srv_;
  ros::WallTimer diag_timer_;
  // Observations on their own queue and thread: an action then costs one wake-up, where a
  // nodelet manager's shared queue hands each callback through a dispatcher (two), and a slow
  // bundle load or AssignUser never delays it.
  // observation_poll > 0 busy-polls that queue first (prec_ros/queue_polling.h). With
  // observation_inline the subscription uses obs_inline_queue_ instead and there is no thread:
  // the delivering thread runs onObservation (prec_ros/inline_callback_queue.h).
  ros::CallbackQueue obs_queue_;
  ros_queue::InlineCallbackQueue obs_inline_queue_;
  std::atomic<bool> obs_stop_{false};
  std::thread obs_thread_;
};

}  // namespace prec::server
