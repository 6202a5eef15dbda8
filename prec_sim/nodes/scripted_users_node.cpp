// scripted_users_node: streams the labels of N scripted users into the collector, the way real
// users' labels would arrive. A shell over prec_core: users::sampleUsers makes the labels (or a
// label file from `prec users sample` is replayed), users::LabelStream decides what to send and
// resend; this file only converts to messages. Parameters: config/scripted_users.yaml.
#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <prec_msgs/LabelAck.h>
#include <prec_msgs/PreferenceLabel.h>
#include <prec_msgs/SubmitLabels.h>
#include <prec_msgs/UserWeights.h>
#include <prec_ros/param_config.h>
#include <ros/ros.h>

#include "data/label_io.h"
#include "data/pool.h"
#include "users/label_stream.h"
#include "users/scripted_users.h"
#include "users/scripted_users_config.h"
#include "util/config.h"
#include "util/error.h"

namespace {

using prec::users::AckKind;
using prec::users::ScriptedUsersConfig;

// Every key comes from config/scripted_users.yaml (loaded into ~ by the launch files) and its
// overrides. config_dir has no usable default: the launch files pass the project's config/.
ScriptedUsersConfig readConfig(const ros::NodeHandle& pnh) {
  const prec::Config params = prec::ros_params::privateConfig(pnh);
  ScriptedUsersConfig c = prec::users::scriptedUsersConfigFrom(params.root());
  const auto refuse = [&](const std::string& key, const std::string& why) {
    throw prec::Error(prec::msg("config ", params.root().origin(key), ": ", key, ": ", why));
  };
  if (c.config_dir.empty())
    refuse("config_dir",
           "is empty: set it to the folder of descriptors.yaml, users.yaml and paper.yaml (the "
           "launch files pass the project's config/)");
  if (c.pool.empty() && c.labels_file.empty())
    refuse("pool", "is empty and so is labels_file: set one");
  return c;
}

prec::users::StreamConfig streamConfigOf(const ScriptedUsersConfig& c) {
  prec::users::StreamConfig s;
  s.rate = c.rate;
  s.window = c.window;
  s.resend_after = c.resend_after;
  return s;
}

// The labels and (when known) the ground truth they come from.
prec::users::SampledLabels makeLabels(const ScriptedUsersConfig& p) {
  if (!p.labels_file.empty()) {
    prec::users::SampledLabels out;
    out.labels = prec::data::loadLabels(p.labels_file);
    // This node plays the users, so it may know their weights; learners never read them.
    if (prec::data::hasGroundTruth(p.labels_file))
      out.truth = prec::data::loadGroundTruth(p.labels_file);
    return out;
  }
  const prec::data::Pool pool = prec::data::loadPool(p.pool);
  prec::users::SampleConfig spec;
  spec.dist = p.dist;
  spec.users = p.users;
  spec.labels_per_user = p.labels_per_user;
  spec.seed = p.seed;
  spec.eta = p.eta;
  spec.pool_path = p.pool;
  const std::string& d = p.config_dir;
  return prec::users::sampleUsers(
      spec, pool,
      prec::users::usersConfigFor(pool.env, p.noise, prec::Config::load(d + "/descriptors.yaml"),
                                  prec::Config::load(d + "/users.yaml"),
                                  prec::Config::load(d + "/paper.yaml")));
}

AckKind ackKind(const prec_msgs::LabelAck& a) {
  if (a.status == prec_msgs::LabelAck::STORED) return AckKind::kStored;
  if (a.status == prec_msgs::LabelAck::DUPLICATE) return AckKind::kDuplicate;
  if (a.status == prec_msgs::LabelAck::RETRY) return AckKind::kRetry;  // the store failed
  return AckKind::kRejected;
}

class ScriptedUsersNode {
 public:
  ScriptedUsersNode(ros::NodeHandle& nh, const ScriptedUsersConfig& p,
                    prec::users::SampledLabels labels)
      : config_(p), labels_(std::move(labels)) {
    const auto& meta = labels_.labels.meta;
    const std::string prefix = p.label_prefix.empty()
                                   ? prec::msg("scripted-", meta.env, "-", meta.dist, "-n",
                                               meta.noise_level, "-s", meta.seed)
                                   : p.label_prefix;
    stream_ = std::make_unique<prec::users::LabelStream>(
        prec::users::streamItems(labels_.labels, prefix), streamConfigOf(p));
    weights_pub_ = nh.advertise<prec_msgs::UserWeights>("user_weights", 1, true);
    publishWeights();
    if (p.transport == "service") {
      use_service_ = true;
      submit_ = nh.serviceClient<prec_msgs::SubmitLabels>("submit_labels");
    } else {  // "topic": the loader accepts no other
      labels_pub_ = nh.advertise<prec_msgs::PreferenceLabel>("labels", p.window + 100);
      acks_sub_ = nh.subscribe("label_acks", 10000, &ScriptedUsersNode::onAck, this,
                               ros::TransportHints().tcpNoDelay());
    }
    updater_.setHardwareID("scripted_users:" + prefix);
    updater_.add("label stream", this, &ScriptedUsersNode::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(p.tick),
                                [this](const ros::WallTimerEvent&) { tick(); });
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0),
                                     [this](const ros::WallTimerEvent&) { updater_.update(); });
    ROS_INFO("scripted_users: %zu labels of %zu users (%s, %s, noise %d) via %s", stream_->size(),
             labels_.labels.user_ids.size(), meta.env.c_str(), meta.dist.c_str(), meta.noise_level,
             p.transport.c_str());
  }

 private:
  void publishWeights() {
    if (labels_.truth.w.rows() == 0) return;  // a file without ground truth
    prec_msgs::UserWeights m;
    m.header.stamp = ros::Time::now();
    m.env = labels_.labels.meta.env;
    m.user_ids = labels_.labels.user_ids;
    for (Eigen::Index i = 0; i < labels_.truth.w.rows(); ++i)
      for (int c = 0; c < 3; ++c) m.weights.push_back(labels_.truth.w(i, c));
    weights_pub_.publish(m);
  }

  bool collectorReady() {
    if (!config_.wait_for_collector) return true;
    if (use_service_) return submit_.exists();
    return labels_pub_.getNumSubscribers() > 0 && acks_sub_.getNumPublishers() > 0;
  }

  prec_msgs::PreferenceLabel toMsg(const prec::users::StreamItem& it) const {
    prec_msgs::PreferenceLabel m;
    m.header.stamp = ros::Time::now();
    m.label_id = it.label_id;
    m.user_id = it.user_id;
    m.segment_id = std::to_string(it.segment);
    m.value = it.value;
    m.has_segment = false;
    return m;
  }

  void tick() {
    if (stream_->done()) {
      if (!reported_done_) {
        const auto& c = stream_->counts();
        ROS_INFO("scripted_users: done, %zu stored, %zu duplicates, %zu rejected, %zu resends",
                 c.stored, c.duplicate, c.rejected, c.resent);
        reported_done_ = true;
      }
      return;
    }
    if (!collectorReady()) {
      ROS_INFO_THROTTLE(5.0, "scripted_users: waiting for the collector");
      return;
    }
    const auto rows = stream_->due(ros::WallTime::now().toSec());
    if (rows.empty()) return;
    if (use_service_) return submitBatch(rows);
    for (std::size_t r : rows) labels_pub_.publish(toMsg(stream_->item(r)));
  }

  void submitBatch(const std::vector<std::size_t>& rows) {
    prec_msgs::SubmitLabels srv;
    for (std::size_t r : rows) srv.request.labels.push_back(toMsg(stream_->item(r)));
    if (!submit_.call(srv)) {  // unacked: the stream resends after resend_after
      ROS_WARN_THROTTLE(1.0, "scripted_users: submit_labels call failed, will resend");
      return;
    }
    for (const auto& a : srv.response.acks) settle(a);
  }

  void onAck(const prec_msgs::LabelAck::ConstPtr& a) { settle(*a); }

  void settle(const prec_msgs::LabelAck& a) {
    const AckKind kind = ackKind(a);
    if (!stream_->ack(a.label_id, kind)) return;  // another sender's label, or a late repeat
    if (kind == AckKind::kRejected)
      ROS_WARN("scripted_users: label '%s' rejected: %s", a.label_id.c_str(), a.reason.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const auto& c = stream_->counts();
    using diagnostic_msgs::DiagnosticStatus;
    stat.summary(c.rejected ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
                 stream_->done() ? "all labels acked" : "streaming");
    stat.add("total", c.total);
    stat.add("sent", c.sent);
    stat.add("resent", c.resent);
    stat.add("stored", c.stored);
    stat.add("duplicate", c.duplicate);
    stat.add("rejected", c.rejected);
    stat.add("in_flight", c.inFlight());
  }

  ScriptedUsersConfig config_;
  prec::users::SampledLabels labels_;
  std::unique_ptr<prec::users::LabelStream> stream_;
  ros::Publisher labels_pub_, weights_pub_;
  ros::Subscriber acks_sub_;
  ros::ServiceClient submit_;
  ros::WallTimer timer_, diag_timer_;
  diagnostic_updater::Updater updater_;
  bool use_service_ = false;
  bool reported_done_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "scripted_users");
  ros::NodeHandle nh, pnh("~");
  try {
    const ScriptedUsersConfig p = readConfig(pnh);
    ScriptedUsersNode node(nh, p, makeLabels(p));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("scripted_users: %s", e.what());
    return 1;
  }
  return 0;
}
