// serving_loopback_bench: observation -> action latency through a running policy server over
// ROS (TCP loopback when the server is its own process). Publishes a hopper-sized observation
// at the sim's control rate, times each until its action arrives (matched by the step number
// the server copies into the action's header.seq), and prints p50 / p99 / max.
// Private parameters: ~rate (Hz, default the hopper control rate 125), ~count (default 2000),
// ~obs_dim (11), ~user (the user whose policy serves; set_active_user is called for it).
#include <prec_msgs/Action.h>
#include <prec_msgs/Observation.h>
#include <prec_msgs/SetActiveUser.h>
#include <ros/ros.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  std::mutex mutex;
  std::vector<Clock::time_point> sent;
  std::vector<double> us;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "serving_loopback_bench");
  ros::NodeHandle nh, pnh("~");
  const double rate = pnh.param("rate", 125.0);
  const int count = pnh.param("count", 2000);
  const int obs_dim = pnh.param("obs_dim", 11);
  const std::string user = pnh.param<std::string>("user", "");
  Timing timing;
  timing.sent.resize(static_cast<std::size_t>(count));
  ros::Subscriber sub = nh.subscribe<prec_msgs::Action>(
      "action", 100,
      [&](const prec_msgs::Action::ConstPtr& a) {
        const auto now = Clock::now();
        std::lock_guard<std::mutex> lock(timing.mutex);
        if (a->header.seq < timing.sent.size())
          timing.us.push_back(
              std::chrono::duration<double, std::micro>(now - timing.sent[a->header.seq]).count());
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher pub = nh.advertise<prec_msgs::Observation>("observation", 100);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  prec_msgs::SetActiveUser srv;
  srv.request.user_id = user;
  if (!ros::service::waitForService("set_active_user", ros::Duration(30)) ||
      !ros::service::call("set_active_user", srv) || !srv.response.success) {
    std::fprintf(stderr, "serving_loopback_bench: set_active_user %s failed: %s\n", user.c_str(),
                 srv.response.message.c_str());
    return 1;
  }
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10);
  while ((pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) &&
         ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  ros::WallDuration(0.5).sleep();
  prec_msgs::Observation obs;
  obs.env = "hopper";
  obs.observation.assign(static_cast<std::size_t>(obs_dim), 0.0f);
  ros::WallRate loop(rate);
  for (int i = 0; i < count && ros::ok(); ++i) {
    obs.step = static_cast<std::uint32_t>(i);
    obs.observation[static_cast<std::size_t>(i % obs_dim)] = 0.001f * static_cast<float>(i % 97);
    {
      std::lock_guard<std::mutex> lock(timing.mutex);
      timing.sent[static_cast<std::size_t>(i)] = Clock::now();
    }
    pub.publish(obs);
    loop.sleep();
  }
  ros::WallDuration(0.5).sleep();
  std::lock_guard<std::mutex> lock(timing.mutex);
  std::vector<double>& us = timing.us;
  if (us.empty()) {
    std::fprintf(stderr, "serving_loopback_bench: no action came back\n");
    return 1;
  }
  std::sort(us.begin(), us.end());
  const auto q = [&](double f) { return us[static_cast<std::size_t>(f * (us.size() - 1))]; };
  std::printf(
      "ROS loopback observation -> action at %.0f Hz: p50 %.0f us  p99 %.0f us  max %.0f us"
      "  (%zu of %d answered)%s\n",
      rate, q(0.5), q(0.99), us.back(), us.size(), count,
      q(0.99) < 1000 ? "" : "  ABOVE the 1 ms goal");
  return 0;
}
