// sim_node: a MuJoCo robot (prec_core's SimRunner) on ROS. Parameters, topics and services
// are documented in config/sim.yaml and docs/world.md; this file only turns messages into
// SimRunner calls and SimRunner frames into messages.
#include <diagnostic_updater/diagnostic_updater.h>
#include <prec_msgs/Action.h>
#include <prec_msgs/Observation.h>
#include <prec_msgs/PauseSim.h>
#include <prec_msgs/ResetSim.h>
#include <prec_msgs/StepSim.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <memory>
#include <utility>

#include "sim_conversions.h"
#include "util/error.h"
#include "world/sim_runner.h"

namespace prec::sim {

namespace {
std::vector<float> toFloats(const Eigen::VectorXd& v) {
  return std::vector<float>(v.data(), v.data() + v.size());
}
}  // namespace

class SimNode {
 public:
  SimNode() : pnh_("~"), updater_(nh_, pnh_) {
    const std::string env = pnh_.param<std::string>("env", "hopper");
    world::SimOptions options;
    options.real_time_factor = pnh_.param("real_time_factor", 1.0);
    options.start_paused = pnh_.param("start_paused", false);
    options.auto_reset = pnh_.param("auto_reset", true);
    options.seed = static_cast<std::uint64_t>(pnh_.param("seed", 0));
    tf_gate_ = world::RateGate("tf_rate", pnh_.param("tf_rate", 50.0));
    joint_gate_ = world::RateGate("joint_state_rate", pnh_.param("joint_state_rate", 50.0));
    clock_gate_ = world::RateGate("clock_rate", pnh_.param("clock_rate", 1000.0));
    prefix_ = pnh_.param<std::string>("frame_prefix", "");
    world_frame_ = pnh_.param<std::string>("world_frame", "world");
    use_sim_time_ = ros::param::param("/use_sim_time", false);

    runner_ = std::make_unique<world::SimRunner>(
        world::makeEnv(env), options,
        [this](const world::SimFrame& f, world::Env& e) { publishFrame(f, e); });
    const mjModel* m = runner_->env().model();
    joint_state_ = jointStateTemplate(m);
    tf_msg_.transforms = bodyTransformTemplate(m, prefix_, world_frame_);

    obs_pub_ = nh_.advertise<prec_msgs::Observation>("observation", 1000);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 1000);
    marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("geom_markers", 1, true);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", 100);
    if (use_sim_time_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 1000);
    marker_pub_.publish(geomMarkers(m, prefix_, world_frame_));

    action_sub_ = nh_.subscribe("action", 10, &SimNode::onAction, this);
    reset_srv_ = nh_.advertiseService("reset", &SimNode::onReset, this);
    step_srv_ = nh_.advertiseService("step", &SimNode::onStep, this);
    pause_srv_ = nh_.advertiseService("pause", &SimNode::onPause, this);

    updater_.setHardwareID("mujoco/" + env);
    updater_.add("simulation", this, &SimNode::diagnose);
    diag_timer_ = nh_.createWallTimer(
        ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_.force_update(); });
    runner_->start();
    ROS_INFO("sim_node: %s, real_time_factor %.3g%s, %s", env.c_str(), options.real_time_factor,
             options.real_time_factor == 0 ? " (as fast as possible)" : "",
             options.start_paused ? "paused" : "running");
  }

  ~SimNode() { runner_->stop(); }

 private:
  ros::Time stamp(const world::SimFrame& f) const {
    return use_sim_time_ ? ros::Time(f.sim_time) : ros::Time::now();
  }

  double wallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }

  // Runs on the stepping thread with the env locked, after every step and reset. The
  // observation goes out every time; /clock at most clock_rate times per wall second,
  // joint_states and /tf at their rates in simulated time. A topic without subscribers is
  // not filled or serialised at all (its rate slots still advance, so what a late subscriber
  // gets does not depend on when others listened).
  void publishFrame(const world::SimFrame& f, world::Env& e) {
    const ros::Time t = stamp(f);
    if (use_sim_time_ && clock_gate_.due(wallSeconds())) publishClock(t);
    if (obs_pub_.getNumSubscribers() > 0) {
      prec_msgs::Observation& o = obs_msg_;  // reused: no allocation per step
      o.header.stamp = t;
      if (o.env != e.name()) o.env = e.name();
      o.episode = f.episode;
      o.step = f.step;
      o.observation.assign(f.obs.data(), f.obs.data() + f.obs.size());
      o.action.assign(f.action.data(), f.action.data() + f.action.size());
      o.reward = f.reward;
      o.terminated = f.terminated;
      o.truncated = f.truncated;
      obs_pub_.publish(o);
    }
    if (joint_gate_.due(f.sim_time)) publishJoints(f, e, t);
    if (tf_gate_.due(f.sim_time)) publishTf(e, t);
  }

  // The latest frame on every decimated topic that has not carried it yet: after a blocking
  // step call, a reset or a pause, so a paused robot's clock, joints and tf are exact.
  void publishLatest() {
    runner_->inspect([this](const world::SimFrame& f, world::Env& e) {
      const ros::Time t = stamp(f);
      if (use_sim_time_) publishClock(t);
      if (std::make_pair(f.episode, f.step) != last_joint_frame_) publishJoints(f, e, t);
      publishTf(e, t);
    });
  }

  void publishClock(const ros::Time& t) {
    if (t <= last_clock_) return;  // never backwards, no repeats (a reset keeps the time)
    last_clock_ = t;
    if (clock_pub_.getNumSubscribers() == 0) return;
    clock_msg_.clock = t;
    clock_pub_.publish(clock_msg_);
  }

  void publishJoints(const world::SimFrame& f, world::Env& e, const ros::Time& t) {
    last_joint_frame_ = {f.episode, f.step};
    if (joint_pub_.getNumSubscribers() == 0) return;
    joint_state_.header.stamp = t;
    fillJointState(e.model(), e.data(), joint_state_);
    joint_pub_.publish(joint_state_);
  }

  void publishTf(world::Env& e, const ros::Time& t) {
    if (t <= last_tf_stamp_) return;  // nothing new (tf2 rejects repeated stamps)
    last_tf_stamp_ = t;
    if (tf_pub_.getNumSubscribers() == 0) return;
    fillBodyTransforms(e.data(), t, tf_msg_.transforms);
    tf_pub_.publish(tf_msg_);
  }

  void onAction(const prec_msgs::Action& msg) {
    Eigen::VectorXd a(msg.data.size());
    for (size_t i = 0; i < msg.data.size(); ++i) a[i] = msg.data[i];
    const std::string reason = runner_->setAction(a);
    if (!reason.empty()) {
      ROS_WARN_THROTTLE(1.0, "sim_node: action rejected (%s); the last good action holds",
                        reason.c_str());
    }
  }

  bool onReset(prec_msgs::ResetSim::Request& req, prec_msgs::ResetSim::Response& res) {
    const world::SimFrame f = runner_->reset(req.seed);
    res.success = true;
    res.message = "episode " + std::to_string(f.episode) + " seed " + std::to_string(req.seed);
    res.observation = toFloats(f.obs);
    publishLatest();
    return true;
  }

  bool onStep(prec_msgs::StepSim::Request& req, prec_msgs::StepSim::Response& res) {
    try {
      std::uint32_t done = 0;
      const world::SimFrame f = runner_->stepBlocking(req.n, &done);
      res.success = true;
      res.steps_done = done;
      res.observation = toFloats(f.obs);
      res.terminated = f.terminated;
      res.truncated = f.truncated;
      res.message = "stepped " + std::to_string(done) + " of " + std::to_string(req.n);
      publishLatest();
    } catch (const Error& e) {
      res.success = false;
      res.message = e.what();
      ROS_WARN("sim_node: %s", e.what());
    }
    return true;
  }

  bool onPause(prec_msgs::PauseSim::Request& req, prec_msgs::PauseSim::Response& res) {
    runner_->setPaused(req.pause);
    if (req.pause) publishLatest();
    res.success = true;
    res.message = req.pause ? "paused" : "running";
    return true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const world::SimRate rate = runner_->sampleRate();
    const world::SimFrame f = runner_->lastFrame();
    const double target = runner_->realTimeFactorTarget();
    const bool paused = runner_->paused();
    if (!paused && target > 0 && rate.real_time_factor < 0.9 * target) {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "real-time factor %.3f below the target %.3f", rate.real_time_factor, target);
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, paused ? "paused" : "running");
    }
    stat.add("env", runner_->env().name());
    stat.add("achieved real_time_factor", rate.real_time_factor);
    stat.add("target real_time_factor", target);
    stat.add("steps per second", rate.steps_per_second);
    stat.add("steps total", runner_->stepsTotal());
    stat.add("episode", f.episode);
    stat.add("step", f.step);
    stat.add("sim time", f.sim_time);
    stat.add("rejected actions", runner_->rejectedActions());
    stat.add("last rejection", runner_->lastRejection());
  }

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<world::SimRunner> runner_;
  ros::Publisher obs_pub_, joint_pub_, marker_pub_, clock_pub_, tf_pub_;
  ros::Subscriber action_sub_;
  ros::ServiceServer reset_srv_, step_srv_, pause_srv_;
  ros::WallTimer diag_timer_;
  // Message buffers, reused on every publish; they and the state below are only touched with
  // the runner's env locked (publishFrame, publishLatest), which also orders the clock.
  sensor_msgs::JointState joint_state_;
  prec_msgs::Observation obs_msg_;
  tf2_msgs::TFMessage tf_msg_;
  rosgraph_msgs::Clock clock_msg_;
  world::RateGate tf_gate_, joint_gate_, clock_gate_;  // sim, sim and wall seconds
  ros::Time last_tf_stamp_, last_clock_;
  std::pair<std::uint64_t, std::uint32_t> last_joint_frame_{~0ull, 0};  // episode, step
  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  std::string prefix_, world_frame_;
  bool use_sim_time_ = false;
};

}  // namespace prec::sim

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  try {
    prec::sim::SimNode node;
    ros::AsyncSpinner spinner(2);  // a blocking step service must not stall actions or timers
    spinner.start();
    ros::waitForShutdown();
  } catch (const prec::Error& e) {
    ROS_FATAL("sim_node: %s", e.what());
    return 1;
  }
  return 0;
}
