#include "policy_server.h"

#include <prec_ros/queue_polling.h>
#include <visualization_msgs/MarkerArray.h>
#include <boost/make_shared.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_set>

#include "data/label_store.h"
#include "data/label_validation.h"
#include "deploy/sha256.h"
#include "util/error.h"

namespace prec::server {

namespace fs = std::filesystem;

namespace {

// Distinct cluster colours (colour-blind friendly Okabe-Ito), cycled for more clusters.
constexpr float kPalette[][3] = {
    {0.90f, 0.62f, 0.00f}, {0.34f, 0.71f, 0.91f}, {0.00f, 0.62f, 0.45f}, {0.94f, 0.89f, 0.26f},
    {0.00f, 0.45f, 0.70f}, {0.84f, 0.37f, 0.00f}, {0.80f, 0.47f, 0.65f}};
constexpr double kActiveScale = 1.8;  // the active user's sphere, x the others'

std::string bytesOf(const std::vector<std::uint8_t>& v) {
  return std::string(v.begin(), v.end());
}

deploy::ReceivedBundle toCore(const prec_msgs::PolicyBundle& m) {
  deploy::ReceivedBundle b;
  b.manifest = m.manifest;
  b.signature = bytesOf(m.signature);
  for (const auto& p : m.policies) {
    if (!p.path.empty()) b.files.emplace_back(p.path, bytesOf(p.weights));
    if (!p.head_path.empty()) b.files.emplace_back(p.head_path, bytesOf(p.head_weights));
  }
  for (const auto& f : m.files) b.files.emplace_back(f.path, bytesOf(f.data));
  return b;
}

}  // namespace

LatencyHistogram::LatencyHistogram(std::vector<double> edges_us)
    : edges_(std::move(edges_us)), counts_(edges_.size() + 1, 0) {}

void LatencyHistogram::add(double us) {
  const auto it = std::lower_bound(edges_.begin(), edges_.end(), us);
  ++counts_[static_cast<std::size_t>(it - edges_.begin())];
  ++total_;
}

double LatencyHistogram::quantileBound(double q) const {
  if (total_ == 0) return 0;
  const double target = q * static_cast<double>(total_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    seen += counts_[i];
    if (static_cast<double>(seen) >= target)
      return i < edges_.size() ? edges_[i] : std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::infinity();
}

PolicyServer::PolicyServer(ros::NodeHandle nh, ros::NodeHandle pnh,
                           const deploy::PolicyServerConfig& config)
    : config_(config),
      nh_(nh),
      pnh_(pnh),
      updater_(nh_, pnh_),
      pool_(data::loadPool(config.pool)),
      pool_sha256_(deploy::sha256FileHex(config.pool)),
      registry_(data::SegmentRegistry::fromPoolFile(config.pool)),
      latency_(config.latency_buckets_us) {
  for (const std::string& k : config.public_keys) keys_.push_back(deploy::loadPublicKey(k));

  // The start-up bundle, else the last one accepted before a restart.
  std::string why;
  if (!config.bundle_dir.empty()) {
    why = tryServe(config.bundle_dir, true);
    if (!why.empty()) refuse(why);
  }
  if (!bundle_ && fs::exists(config.accepted_bundle_dir)) {
    why = tryServe(config.accepted_bundle_dir, false);
    if (!why.empty()) refuse(why);
  }
  if (!bundle_) ROS_WARN("policy_server: no bundle served yet; waiting on policy_bundle");

  action_pub_ = nh_.advertise<prec_msgs::Action>("action", config.action_queue_size);
  map_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("cluster_map", 1, true);
  ros::SubscribeOptions obs_options = ros::SubscribeOptions::create<prec_msgs::Observation>(
      "observation", config.observation_queue_size,
      [this](const prec_msgs::Observation::ConstPtr& m) { onObservation(m); }, ros::VoidPtr(),
      config.observation_inline ? static_cast<ros::CallbackQueueInterface*>(&obs_inline_queue_)
                                : &obs_queue_);
  obs_options.transport_hints = ros::TransportHints().tcpNoDelay();
  obs_sub_ = nh_.subscribe(obs_options);
  if (!config.observation_inline)
    obs_thread_ = std::thread([this] {
      while (!obs_stop_) ros_queue::callAvailablePolling(obs_queue_, config_.observation_poll, 0.1);
    });
  bundle_sub_ =
      nh_.subscribe("policy_bundle", config.bundle_queue_size, &PolicyServer::onBundle, this);
  assignment_sub_ = nh_.subscribe("cluster_assignment", config.bundle_queue_size,
                                  &PolicyServer::onClusterAssignment, this);
  weights_sub_ = nh_.subscribe("user_weights", 1, &PolicyServer::onUserWeights, this);
  assign_srv_ = nh_.advertiseService("assign_user", &PolicyServer::onAssignUser, this);
  active_srv_ = nh_.advertiseService("set_active_user", &PolicyServer::onSetActiveUser, this);

  updater_.setHardwareID("prec_policy_server");
  updater_.add("policy server", this, &PolicyServer::diagnose);
  diag_timer_ =
      nh_.createWallTimer(ros::WallDuration(config.diagnostics_period),
                          [this](const ros::WallTimerEvent&) { updater_.force_update(); });
  std::lock_guard<std::mutex> lock(mutex_);
  publishMap();
}

PolicyServer::~PolicyServer() {
  obs_stop_ = true;
  obs_queue_.disable();         // wakes the observation thread
  obs_inline_queue_.disable();  // no delivering thread runs onObservation after this
  if (obs_thread_.joinable()) obs_thread_.join();
  obs_sub_.shutdown();  // before the queues go
}

std::string PolicyServer::tryServe(const std::string& dir, bool persist) {
  std::shared_ptr<deploy::ServedBundle> next;
  try {
    next = std::make_shared<deploy::ServedBundle>(
        deploy::loadServedBundle(dir, keys_, pool_, pool_sha256_));
    if (persist && fs::absolute(dir) != fs::absolute(config_.accepted_bundle_dir)) {
      deploy::persistBundle(dir, config_.accepted_bundle_dir);
      next->dir = config_.accepted_bundle_dir;
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  bundle_ = next;
  table_.reset(bundle_->manifest.k, bundle_->manifestUsers());
  applyAssignment();
  resolveActive();
  if (map_pub_) publishMap();
  ROS_INFO("policy_server: serving bundle %s (run %s, k %d, %zu policies; %s)", dir.c_str(),
           bundle_->manifest.run_id.c_str(), bundle_->manifest.k, bundle_->policies.size(),
           bundle_->verdict.summary().c_str());
  return "";
}

void PolicyServer::refuse(const std::string& reason) {
  ROS_ERROR("policy_server: refused a bundle, keeping the served one: %s", reason.c_str());
  std::lock_guard<std::mutex> lock(mutex_);
  ++refusals_;
  last_refusal_ = reason;
}

void PolicyServer::onObservation(const prec_msgs::Observation::ConstPtr& msg) {
  const auto start = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bundle_ || active_policy_ < 0) {
    ++idle_observations_;
    return;
  }
  policy::Policy& policy = bundle_->policies[static_cast<std::size_t>(active_policy_)];
  const std::string problem =
      deploy::observationProblem(msg->observation.data(), msg->observation.size(), policy.obsDim());
  if (!problem.empty()) {
    ++rejected_observations_;
    last_rejected_observation_ = problem;
    ROS_WARN_THROTTLE(1.0, "policy_server: observation rejected: %s", problem.c_str());
    return;
  }
  // A fresh message each time: a subscriber in the same nodelet manager keeps the pointer.
  auto action = boost::make_shared<prec_msgs::Action>();
  action->header.stamp = msg->header.stamp;
  action->header.seq = msg->step;
  action->data.resize(static_cast<std::size_t>(policy.actDim()));
  policy.act(msg->observation.data(), action->data.data());
  action_pub_.publish(action);
  ++actions_;
  latency_.add(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
}

void PolicyServer::onBundle(const prec_msgs::PolicyBundle::ConstPtr& msg) {
  const std::string incoming = config_.accepted_bundle_dir + ".incoming";
  std::string why;
  try {
    deploy::writeReceivedBundle(incoming, toCore(*msg));
    why = tryServe(incoming, true);
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::error_code ignored;
  fs::remove_all(incoming, ignored);
  if (!why.empty()) refuse(msg->run_id.empty() ? why : "run " + msg->run_id + ": " + why);
}

void PolicyServer::onClusterAssignment(const prec_msgs::ClusterAssignment::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  assignment_ = msg;
  applyAssignment();
  resolveActive();
  publishMap();
}

void PolicyServer::applyAssignment() {
  if (!bundle_ || !assignment_) return;
  const prec_msgs::ClusterAssignment& m = *assignment_;
  if (!m.run_id.empty() && m.run_id != bundle_->manifest.run_id) {
    ROS_INFO(
        "policy_server: cluster_assignment of run %s kept until its bundle is served "
        "(serving run %s)",
        m.run_id.c_str(), bundle_->manifest.run_id.c_str());
    return;
  }
  try {
    std::vector<unsigned> clusters(m.clusters.begin(), m.clusters.end());
    table_.apply(static_cast<int>(m.k), m.user_ids, clusters, m.responsibilities);
  } catch (const std::exception& e) {
    ROS_ERROR("policy_server: cluster_assignment ignored: %s", e.what());
  }
}

void PolicyServer::onUserWeights(const prec_msgs::UserWeights::ConstPtr& msg) {
  if (msg->weights.size() != 3 * msg->user_ids.size()) {
    ROS_ERROR(
        "policy_server: user_weights ignored: weights: %zu values for %zu users (need 3 each)",
        msg->weights.size(), msg->user_ids.size());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  weights_.clear();
  for (std::size_t i = 0; i < msg->user_ids.size(); ++i)
    weights_[msg->user_ids[i]] =
        Eigen::Vector3d(msg->weights[3 * i], msg->weights[3 * i + 1], msg->weights[3 * i + 2]);
  publishMap();
}

bool PolicyServer::onAssignUser(prec_msgs::AssignUser::Request& req,
                                prec_msgs::AssignUser::Response& res) {
  res.success = false;
  std::shared_ptr<deploy::ServedBundle> bundle;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    bundle = bundle_;
  }
  try {
    if (!bundle) throw Error("no bundle is served yet");
    if (auto bad = data::validateUserId(req.user_id)) throw Error(bad->message);
    deploy::UserLabels labels;
    std::unordered_set<std::string> ids;
    auto addLabel = [&](const std::string& field, const std::string& segment_id, float value) {
      const auto row = registry_.row(segment_id);
      if (!row)
        throw Error(msg(field, ".segment_id: '", segment_id, "' is not a segment of the pool (0..",
                        registry_.segmentCount() - 1, ")"));
      labels.segment.push_back(static_cast<std::int64_t>(*row));
      labels.value.push_back(value);
    };
    for (std::size_t i = 0; i < req.labels.size(); ++i) {
      const auto& l = req.labels[i];
      const std::string field = msg("labels[", i, "]");
      if (l.user_id != req.user_id)
        throw Error(msg(field, ".user_id: '", l.user_id, "' is not the request's user_id '",
                        req.user_id, "'"));
      if (l.has_segment)
        throw Error(msg(field,
                        ".has_segment: true: an inline segment has no pool features; "
                        "label a pool segment id"));
      if (!l.label_id.empty()) ids.insert(l.label_id);
      addLabel(field, l.segment_id, l.value);
    }
    if (!config_.label_store.empty()) {
      data::LabelStore store(config_.label_store, data::LabelStore::Open::kMustExist);
      store.forEach([&](const data::CollectedLabel& l) {
        if (l.user_id != req.user_id || l.has_segment || ids.count(l.label_id)) return;
        addLabel("stored label " + l.label_id, l.segment_id, l.value);
      });
    }
    const int suggest = req.suggest > 0 ? static_cast<int>(req.suggest) : config_.suggest;
    const deploy::NewUserAssignment a =
        bundle->assigner->assign(labels, config_.min_labels, suggest);
    const int k = bundle->manifest.k;
    Eigen::VectorXd gamma = Eigen::VectorXd::Zero(k);
    for (std::size_t i = 0; i < bundle->assignable.size(); ++i)
      gamma[bundle->assignable[i]] = a.e_step.gamma[static_cast<Eigen::Index>(i)];
    const int cluster = bundle->assignable[static_cast<std::size_t>(a.e_step.cluster)];
    res.cluster = static_cast<std::uint32_t>(cluster);
    for (int c = 0; c < k; ++c) res.responsibilities.push_back(static_cast<float>(gamma[c]));
    res.confidence = static_cast<float>(a.confidence);
    res.labels_used = static_cast<std::uint32_t>(a.labels_used);
    for (std::int64_t row : a.suggested) res.suggested_segments.push_back(std::to_string(row));
    res.success = true;
    res.message = msg("assigned to cluster ", cluster, " with confidence ", a.confidence, " from ",
                      a.labels_used, " labels");
    std::lock_guard<std::mutex> lock(mutex_);
    if (bundle == bundle_) {  // a bundle swapped in meanwhile has its own table
      table_.set(req.user_id, cluster, gamma);
      users_served_.insert(req.user_id);
      resolveActive();
      publishMap();
    }
  } catch (const std::exception& e) {
    res.message = e.what();
    ROS_WARN("policy_server: assign_user %s refused: %s", req.user_id.c_str(), e.what());
  }
  return true;
}

bool PolicyServer::onSetActiveUser(prec_msgs::SetActiveUser::Request& req,
                                   prec_msgs::SetActiveUser::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  if (!bundle_) {
    res.message = "no bundle is served yet";
    return true;
  }
  const deploy::UserEntry* e = table_.find(req.user_id);
  if (!e) {
    res.message = msg("user_id: '", req.user_id, "' is not assigned (call assign_user first)");
    return true;
  }
  if (bundle_->servedIndex(e->cluster) < 0) {
    const auto& clusters = bundle_->manifest.clusters;
    const bool withheld = e->cluster >= 0 && e->cluster < static_cast<int>(clusters.size()) &&
                          clusters[static_cast<std::size_t>(e->cluster)].withheld;
    res.message = withheld ? msg("user_id: '", req.user_id, "' is in cluster ", e->cluster,
                                 ", whose policy failed the validation gate and is withheld: "
                                 "there is no validated policy to serve")
                           : msg("user_id: '", req.user_id, "' is in cluster ", e->cluster,
                                 ", which the bundle does not serve");
    return true;
  }
  active_user_ = req.user_id;
  resolveActive();
  publishMap();
  res.success = true;
  res.cluster = static_cast<std::uint32_t>(e->cluster);
  res.message = msg("cluster ", e->cluster, "'s policy now drives the sim for ", req.user_id);
  ROS_INFO("policy_server: %s", res.message.c_str());
  return true;
}

void PolicyServer::resolveActive() {
  active_policy_ = -1;
  if (!bundle_ || active_user_.empty()) return;
  if (const deploy::UserEntry* e = table_.find(active_user_))
    active_policy_ = bundle_->servedIndex(e->cluster);
}

void PolicyServer::publishMap() {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = config_.map_frame;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  const ros::Time now = ros::Time::now();
  int id = 0;
  for (const deploy::MapPoint& p : table_.layout(weights_)) {
    const bool active = p.user_id == active_user_;
    const float* rgb = kPalette[static_cast<std::size_t>(p.cluster) % std::size(kPalette)];
    visualization_msgs::Marker s;
    s.header.frame_id = config_.map_frame;
    s.header.stamp = now;
    s.ns = "users";
    s.id = id++;
    s.type = visualization_msgs::Marker::SPHERE;
    s.action = visualization_msgs::Marker::ADD;
    s.pose.position.x = p.x * config_.map_scale;
    s.pose.position.y = p.y * config_.map_scale;
    s.pose.position.z = config_.map_height;
    s.pose.orientation.w = 1;
    s.scale.x = s.scale.y = s.scale.z = config_.sphere_diameter * (active ? kActiveScale : 1.0);
    s.color.r = rgb[0];
    s.color.g = rgb[1];
    s.color.b = rgb[2];
    s.color.a = 1;
    array.markers.push_back(s);
    visualization_msgs::Marker t = s;
    t.ns = "labels";
    t.id = id++;
    t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    t.pose.position.z += config_.sphere_diameter * 1.5;
    t.scale.x = t.scale.y = 0;
    t.scale.z = config_.sphere_diameter * (active ? 1.0 : 0.6);
    t.color.r = t.color.g = t.color.b = 1;
    t.text = (active ? "> " : "") + p.user_id + " (c" + std::to_string(p.cluster) + ")";
    array.markers.push_back(t);
  }
  map_pub_.publish(array);
}

void PolicyServer::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bundle_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no bundle served");
  else if (refusals_ > 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "serving; bundles refused");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "serving");
  stat.add("bundle run_id", bundle_ ? bundle_->manifest.run_id : "");
  stat.add("bundle dir", bundle_ ? bundle_->dir : "");
  stat.add("bundle verdict", bundle_ ? bundle_->verdict.summary() : "");
  stat.add("users in table", table_.entries().size());
  stat.add("users served", users_served_.size());
  stat.add("active user", active_user_);
  stat.add("bundles refused", refusals_);
  stat.add("last refusal", last_refusal_);
  stat.add("observations rejected", rejected_observations_);
  stat.add("last rejected observation", last_rejected_observation_);
  stat.add("observations without an active policy", idle_observations_);
  stat.add("actions", actions_);
  stat.add("observations answered", config_.observation_inline ? "inline, on the delivering thread"
                                                               : "on the observation thread");
  if (config_.observation_inline)
    stat.add("observation callbacks not run", obs_inline_queue_.notRun());
  stat.add("latency p50 <= us", latency_.quantileBound(0.5));
  stat.add("latency p99 <= us", latency_.quantileBound(0.99));
  const auto& edges = latency_.edges();
  const auto& counts = latency_.counts();
  for (std::size_t i = 0; i < counts.size(); ++i)
    stat.add(i < edges.size() ? msg("latency <= ", edges[i], " us")
                              : msg("latency > ", edges.back(), " us"),
             counts[i]);
}

}  // namespace prec::server
