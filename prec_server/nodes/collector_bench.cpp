// collector_bench: measures durable ingest throughput of a running collector_node.
//   _mode:=service  sends _labels labels as SubmitLabels batches of _batch (each call returns
//                   after the commit is durable)
//   _mode:=topic    publishes _labels labels on `labels`, at most _window without an ack, and
//                   stops the clock at the last ack (acks are sent after the commit)
// Prints one line "<mode>: N labels in T s = R labels/s" and exits 1 if any label was not stored.
#include <prec_msgs/LabelAck.h>
#include <prec_msgs/PreferenceLabel.h>
#include <prec_msgs/SubmitLabels.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <cstdio>

namespace {

struct Options {
  std::string mode;
  int labels;
  int batch;
  int window;
  int segments;  // segment ids "0".."segments-1" must exist in the collector's pool
  std::string prefix;
};

prec_msgs::PreferenceLabel makeLabel(const Options& o, int i) {
  prec_msgs::PreferenceLabel m;
  m.header.stamp = ros::Time::now();
  m.label_id = o.prefix + std::to_string(i);
  m.user_id = "bench_user_" + std::to_string(i % 30);
  m.segment_id = std::to_string(i % o.segments);
  m.value = static_cast<float>(i % 3) * 0.5f;
  return m;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int runService(ros::NodeHandle& nh, const Options& o) {
  ros::ServiceClient client = nh.serviceClient<prec_msgs::SubmitLabels>("submit_labels", true);
  if (!client.waitForExistence(ros::Duration(30))) {
    std::fprintf(stderr, "collector_bench: no submit_labels service\n");
    return 1;
  }
  int stored = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int first = 0; first < o.labels; first += o.batch) {
    prec_msgs::SubmitLabels srv;
    for (int i = first; i < std::min(o.labels, first + o.batch); ++i) {
      srv.request.labels.push_back(makeLabel(o, i));
    }
    if (!client.call(srv)) {
      std::fprintf(stderr, "collector_bench: submit_labels call failed\n");
      return 1;
    }
    for (const auto& a : srv.response.acks) stored += a.status == prec_msgs::LabelAck::STORED;
  }
  const double s = secondsSince(t0);
  std::printf("service: %d labels in %.3f s = %.0f labels/s (batch %d, %d stored)\n", o.labels, s,
              o.labels / s, o.batch, stored);
  return stored == o.labels ? 0 : 1;
}

int runTopic(ros::NodeHandle& nh, const Options& o) {
  std::atomic<int> acked{0}, stored{0};
  ros::Subscriber acks = nh.subscribe<prec_msgs::LabelAck>(
      "label_acks", 100000,
      [&](const prec_msgs::LabelAck::ConstPtr& a) {
        stored += a->status == prec_msgs::LabelAck::STORED;
        ++acked;
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = nh.advertise<prec_msgs::PreferenceLabel>("labels", 100000);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30);
  while ((pub.getNumSubscribers() == 0 || acks.getNumPublishers() == 0) &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  if (pub.getNumSubscribers() == 0 || acks.getNumPublishers() == 0) {
    std::fprintf(stderr, "collector_bench: collector not connected\n");
    return 1;
  }
  ros::WallDuration(0.5).sleep();  // both links fully up
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < o.labels; ++i) {
    while (i - acked.load() >= o.window) ros::WallDuration(0.0002).sleep();
    pub.publish(makeLabel(o, i));
  }
  const ros::WallTime ack_deadline = ros::WallTime::now() + ros::WallDuration(60);
  while (acked.load() < o.labels && ros::WallTime::now() < ack_deadline) {
    ros::WallDuration(0.0005).sleep();
  }
  const double s = secondsSince(t0);
  std::printf("topic: %d labels in %.3f s = %.0f labels/s (window %d, %d acked, %d stored)\n",
              o.labels, s, o.labels / s, o.window, acked.load(), stored.load());
  return stored.load() == o.labels ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "collector_bench", ros::init_options::AnonymousName);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  Options o;
  pnh.param<std::string>("mode", o.mode, "service");
  pnh.param("labels", o.labels, 20000);
  pnh.param("batch", o.batch, 500);
  pnh.param("window", o.window, 5000);
  pnh.param("segments", o.segments, 6);
  pnh.param<std::string>("prefix", o.prefix,
                         "bench-" + std::to_string(ros::WallTime::now().toNSec()) + "-");
  if (o.labels < 1 || o.batch < 1 || o.window < 1 || o.segments < 1) {
    std::fprintf(stderr, "collector_bench: _labels, _batch, _window, _segments must be >= 1\n");
    return 2;
  }
  if (o.mode == "service") return runService(nh, o);
  if (o.mode == "topic") return runTopic(nh, o);
  std::fprintf(stderr, "collector_bench: _mode '%s' is not one of service, topic\n",
               o.mode.c_str());
  return 2;
}
