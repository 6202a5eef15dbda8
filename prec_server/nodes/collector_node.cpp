// collector_node: validates and durably stores PreferenceLabels (topic `labels` and service
// `submit_labels`), acks each topic label on `label_acks` after its batch is committed,
// publishes latched `collector_stats` and diagnostics, and exports through `export_labels`.
// All logic is in prec::data::Collector; this file converts messages and times the batches.
#include <diagnostic_updater/diagnostic_updater.h>
#include <prec_msgs/CollectorStats.h>
#include <prec_msgs/ExportLabels.h>
#include <prec_msgs/LabelAck.h>
#include <prec_msgs/PreferenceLabel.h>
#include <prec_msgs/SubmitLabels.h>
#include <prec_ros/param_config.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <csignal>
#include <memory>

#include "data/collector.h"
#include "data/collector_config.h"
#include "data/label_export.h"
#include "util/error.h"

namespace {

using prec::data::Ack;
using prec::data::CollectedLabel;

// Set by SIGINT/SIGTERM; the main loop then flushes the pending batch before shutting down.
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

CollectedLabel toCore(const prec_msgs::PreferenceLabel& m) {
  CollectedLabel l;
  l.label_id = m.label_id;
  l.user_id = m.user_id;
  l.segment_id = m.segment_id;
  l.value = m.value;
  l.stamp = m.header.stamp.toSec();
  l.has_segment = m.has_segment;
  if (m.has_segment) {
    l.segment.env = m.segment.env;
    l.segment.length = m.segment.length;
    l.segment.state_dim = m.segment.state_dim;
    l.segment.action_dim = m.segment.action_dim;
    l.segment.states = m.segment.states;
    l.segment.actions = m.segment.actions;
    l.segment.next_states = m.segment.next_states;
  }
  return l;
}

prec_msgs::LabelAck toMsg(const Ack& a) {
  prec_msgs::LabelAck m;
  m.label_id = a.label_id;
  m.status = static_cast<std::uint8_t>(a.status);
  // A label refused because the commit failed is not invalid: the sender may send it again.
  if (a.status == prec::data::AckStatus::kRejected && a.reason_code == prec::data::kStoreFailure)
    m.status = prec_msgs::LabelAck::RETRY;
  m.reason = a.reason;
  return m;
}

// Every key comes from config/collector.yaml (loaded into ~ by the launch files) and its
// overrides; the pool is the one key without a usable default.
prec::data::CollectorConfig readConfig(const ros::NodeHandle& pnh) {
  const prec::Config params = prec::ros_params::privateConfig(pnh);
  prec::data::CollectorConfig c = prec::data::collectorConfigFrom(params.root());
  if (c.segment_pool.empty()) {
    throw prec::Error(prec::msg("config ", params.root().origin("segment_pool"),
                                ": segment_pool: is empty (need a pool file)"));
  }
  return c;
}

class CollectorNode {
 public:
  CollectorNode(ros::NodeHandle& nh, const prec::data::CollectorConfig& p) : config_(p) {
    auto registry = prec::data::SegmentRegistry::fromPoolFile(p.segment_pool);
    if (!p.env.empty() && p.env != registry.env()) {
      throw prec::Error(prec::msg("~env: '", p.env, "' is not the env of ~segment_pool ",
                                  p.segment_pool, " ('", registry.env(), "')"));
    }
    collector_ = std::make_unique<prec::data::Collector>(p.db_path, std::move(registry));
    acks_ = nh.advertise<prec_msgs::LabelAck>("label_acks", p.queue_size);
    stats_pub_ = nh.advertise<prec_msgs::CollectorStats>("collector_stats", 1, true);
    labels_ = nh.subscribe("labels", p.queue_size, &CollectorNode::onLabel, this,
                           ros::TransportHints().tcpNoDelay());
    submit_ = nh.advertiseService("submit_labels", &CollectorNode::onSubmit, this);
    export_ = nh.advertiseService("export_labels", &CollectorNode::onExport, this);
    batch_timer_ = nh.createWallTimer(ros::WallDuration(p.batch_max_latency_ms / 1000.0),
                                      [this](const ros::WallTimerEvent&) { flush(); });
    stats_timer_ = nh.createWallTimer(ros::WallDuration(p.stats_period),
                                      [this](const ros::WallTimerEvent&) { publishStats(false); });
    updater_.setHardwareID("prec_collector:" + p.db_path);
    updater_.add("label store", this, &CollectorNode::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0),
                                     [this](const ros::WallTimerEvent&) { updater_.update(); });
    const auto n = collector_->counts();
    ROS_INFO("collector: %s, pool %s (%s, %lu segments), %lu labels stored", p.db_path.c_str(),
             p.segment_pool.c_str(), collector_->registry().env().c_str(),
             static_cast<unsigned long>(collector_->registry().segmentCount()),
             static_cast<unsigned long>(n.stored_total));
    publishStats(true);
  }

  // Commits whatever is pending, then acks it. Called on shutdown too.
  void flush() {
    if (pending_.empty()) return;
    std::vector<CollectedLabel> batch;
    batch.swap(pending_);
    const std::vector<Ack> acks = ingest(batch);
    for (const Ack& a : acks) acks_.publish(toMsg(a));
  }

  void publishStats(bool force) {
    const auto n = collector_->counts();
    const std::uint64_t seen = n.stored_total + n.duplicates_total + n.rejected_total;
    if (!force && seen == last_stats_seen_) return;
    last_stats_seen_ = seen;
    prec_msgs::CollectorStats m;
    m.stamp = ros::Time::now();
    m.stored_total = n.stored_total;
    m.duplicates_total = n.duplicates_total;
    m.rejected_total = n.rejected_total;
    for (const auto& [user, count] : n.per_user) {
      m.user_ids.push_back(user);
      m.user_label_counts.push_back(count);
    }
    for (const auto& [reason, count] : n.rejects_by_reason) {
      m.reject_reasons.push_back(reason);
      m.reject_counts.push_back(count);
    }
    stats_pub_.publish(m);
  }

 private:
  std::vector<Ack> ingest(const std::vector<CollectedLabel>& labels) {
    std::vector<Ack> acks = collector_->ingest(labels);
    for (const Ack& a : acks) {
      if (a.status != prec::data::AckStatus::kRejected) continue;
      if (a.reason_code == prec::data::kStoreFailure) {
        ROS_ERROR_THROTTLE(1.0, "collector: %s", a.reason.c_str());
      } else {
        ROS_WARN_THROTTLE(1.0, "collector: rejected label '%s': %s", a.label_id.c_str(),
                          a.reason.c_str());
      }
    }
    return acks;
  }

  void onLabel(const prec_msgs::PreferenceLabel::ConstPtr& m) {
    pending_.push_back(toCore(*m));
    if (static_cast<int>(pending_.size()) >= config_.batch_max_labels) flush();
  }

  bool onSubmit(prec_msgs::SubmitLabels::Request& req, prec_msgs::SubmitLabels::Response& res) {
    flush();  // keep arrival order between the topic and the service
    std::vector<CollectedLabel> batch;
    batch.reserve(req.labels.size());
    for (const auto& m : req.labels) batch.push_back(toCore(m));
    for (const Ack& a : ingest(batch)) res.acks.push_back(toMsg(a));
    return true;
  }

  bool onExport(prec_msgs::ExportLabels::Request& req, prec_msgs::ExportLabels::Response& res) {
    flush();
    try {
      const auto s = prec::data::exportLabels(collector_->store(), req.format, req.path);
      res.success = true;
      res.count = s.written;
      res.message = prec::msg("wrote ", s.written, " labels to ", req.path);
      if (s.skipped_inline > 0) {
        res.message += prec::msg(" (", s.skipped_inline,
                                 " inline-segment labels left out: no pool row; use csv)");
      }
    } catch (const std::exception& e) {
      res.success = false;
      res.count = 0;
      res.message = e.what();
      ROS_ERROR("collector: export failed: %s", e.what());
    }
    return true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const auto n = collector_->counts();
    if (!n.last_commit_ok) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "last commit failed");
      stat.add("last store error", n.last_error);
    } else if (n.rejected_total > 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "storing; some labels rejected");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "storing");
    }
    stat.add("db_path", config_.db_path);
    stat.add("segment_pool", config_.segment_pool);
    stat.add("stored_total", n.stored_total);
    stat.add("duplicates_total", n.duplicates_total);
    stat.add("rejected_total", n.rejected_total);
    stat.add("users", n.per_user.size());
    stat.add("batches", n.batches);
    stat.add("commit_failures", n.commit_failures);
    stat.add("last_commit_ms", n.last_commit_seconds * 1e3);
    stat.add("pending", pending_.size());
    for (const auto& [reason, count] : n.rejects_by_reason) stat.add("rejects: " + reason, count);
  }

  prec::data::CollectorConfig config_;
  std::unique_ptr<prec::data::Collector> collector_;
  std::vector<CollectedLabel> pending_;
  ros::Publisher acks_, stats_pub_;
  ros::Subscriber labels_;
  ros::ServiceServer submit_, export_;
  ros::WallTimer batch_timer_, stats_timer_, diag_timer_;
  diagnostic_updater::Updater updater_;
  std::uint64_t last_stats_seen_ = ~std::uint64_t{0};
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "collector", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<CollectorNode> node;
  try {
    node = std::make_unique<CollectorNode>(nh, readConfig(pnh));
  } catch (const std::exception& e) {
    ROS_FATAL("collector: %s", e.what());
    return 1;
  }
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  while (ros::ok() && !g_stop) queue->callAvailable(ros::WallDuration(0.05));
  // Clean shutdown: commit and ack the pending batch before leaving.
  node->flush();
  node->publishStats(true);
  ros::WallDuration(0.2).sleep();  // let the last acks and stats leave the socket
  ros::shutdown();
  return 0;
}
