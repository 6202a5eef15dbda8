// learner_node: the actionlib server `learn` (prec_msgs/Learn) around pipeline::train. A goal
// is checked before it is accepted (a bad one is rejected with the reason), trained in a worker
// thread (feedback from its progress, cancel = the pipeline's cancel flag, a goal for an
// existing run id resumes it), and on a validated result the signed bundle it wrote is
// published latched on `policy_bundle` with the assignment on `cluster_assignment`.
// All logic is in prec::pipeline; this file converts messages and owns the thread.
#include <actionlib/server/action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <prec_msgs/ClusterAssignment.h>
#include <prec_msgs/LearnAction.h>
#include <prec_msgs/PolicyBundle.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <prec_ros/param_config.h>
#include <nlohmann/json.hpp>

#include "deploy/bundle.h"
#include "pipeline/learner_config.h"
#include "pipeline/run_dir.h"
#include "pipeline/train.h"
#include "util/config.h"
#include "util/error.h"

namespace {

namespace fs = std::filesystem;
using LearnServer = actionlib::ActionServer<prec_msgs::LearnAction>;
using GoalHandle = LearnServer::GoalHandle;
using prec::pipeline::TrainProgress;
using prec::pipeline::TrainRequest;
using prec::pipeline::TrainResult;

// Set by SIGINT/SIGTERM; the main loop then cancels the worker and joins it.
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

prec::pipeline::LearnerConfig readConfig(const ros::NodeHandle& pnh) {
  return prec::pipeline::learnerConfigFrom(prec::ros_params::privateConfig(pnh).root());
}

std::string readWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw prec::Error(prec::msg("bundle: cannot read ", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

std::string validationSummary(const prec::deploy::ClusterValidation& v) {
  nlohmann::json checks = nlohmann::json::array();
  for (const prec::deploy::ValidationCheck& c : v.checks)
    checks.push_back({{"name", c.name},
                      {"value", c.value},
                      {"threshold", c.threshold},
                      {"passed", c.passed},
                      {"detail", c.detail}});
  return nlohmann::json{{"passed", v.passed}, {"checks", checks}}.dump();
}

prec_msgs::BundleFile fileMessage(const std::string& dir, const prec::deploy::BundleFileRef& ref) {
  prec_msgs::BundleFile f;
  f.path = ref.file;
  f.sha256 = ref.sha256;
  f.data = bytesOf(prec::deploy::readBundleFile(dir, ref));
  return f;
}

// The bundle directory as one message: the manifest and signature byte for byte, and every file
// the manifest names, read through its hash check.
prec_msgs::PolicyBundle bundleMessage(const std::string& dir) {
  prec_msgs::PolicyBundle m;
  m.header.stamp = ros::Time::now();
  m.manifest = readWholeFile(fs::path(dir) / prec::deploy::kManifestFileName);
  const prec::deploy::Manifest manifest = prec::deploy::manifestFromJson(m.manifest);
  std::string why;
  const auto signature = prec::deploy::parseSignatureFile(
      readWholeFile(fs::path(dir) / prec::deploy::kSignatureFileName), &why);
  if (!signature) throw prec::Error(prec::msg("bundle ", dir, ": manifest.sig: ", why));
  m.signature.assign(signature->begin(), signature->end());
  m.run_id = manifest.run_id;
  m.env = manifest.env;
  m.k = static_cast<std::uint32_t>(manifest.k);
  m.bundle_dir = dir;
  for (const prec::deploy::ClusterManifest& c : manifest.clusters) {
    if (!c.head) continue;  // dropped (empty); a withheld cluster sends its head, no policy
    prec_msgs::PolicyArtifact p;
    p.cluster = static_cast<std::uint32_t>(c.index);
    p.format_version = "prec_policy";
    if (c.policy) {
      p.path = c.policy->file;
      p.weights = bytesOf(prec::deploy::readBundleFile(dir, *c.policy));
      p.sha256 = c.policy->sha256;
    }
    p.head_path = c.head->file;
    p.head_weights = bytesOf(prec::deploy::readBundleFile(dir, *c.head));
    p.head_sha256 = c.head->sha256;
    p.validated = c.validation.passed;
    p.validation_summary = validationSummary(c.validation);
    m.policies.push_back(std::move(p));
  }
  m.files.push_back(fileMessage(dir, manifest.encoder));
  m.files.push_back(fileMessage(dir, manifest.report));
  return m;
}

prec_msgs::ClusterAssignment assignmentMessage(const TrainResult& r, int k) {
  prec_msgs::ClusterAssignment m;
  m.header.stamp = ros::Time::now();
  m.run_id = r.run_id;
  m.k = static_cast<std::uint32_t>(k);
  m.user_ids = r.user_ids;
  m.clusters.assign(r.assignment.begin(), r.assignment.end());
  m.responsibilities.assign(r.responsibilities.begin(), r.responsibilities.end());
  return m;
}

prec::pipeline::LearnGoal goalOf(const prec_msgs::LearnGoal& g) {
  prec::pipeline::LearnGoal out;
  out.k = static_cast<int>(g.k);
  out.env = g.env;
  out.config_path = g.config_path;
  out.config_yaml = g.config_yaml;
  out.run_id = g.run_id;
  out.pool_path = g.pool_path;
  out.labels_db = g.labels_db;
  return out;
}

// One goal being trained: the worker thread writes progress and the outcome under the mutex;
// the main thread sends them.
struct Job {
  GoalHandle goal;
  TrainRequest request;
  std::atomic<bool> cancel{false};
  std::mutex mutex;
  // Not yet sent as feedback: the latest progress of each stage reported since the last send,
  // so throttling drops updates within a stage but never a whole (short) stage.
  std::vector<TrainProgress> progress;
  TrainProgress last_progress;
  bool finished = false;
  bool cancelled = false;
  std::optional<TrainResult> result;
  std::string error;
  std::thread thread;
};

class LearnerNode {
 public:
  LearnerNode(ros::NodeHandle& nh, const prec::pipeline::LearnerConfig& config)
      : config_(config), server_(nh, "learn", false) {
    bundle_pub_ = nh.advertise<prec_msgs::PolicyBundle>("policy_bundle", 1, true);
    assignment_pub_ = nh.advertise<prec_msgs::ClusterAssignment>("cluster_assignment", 1, true);
    server_.registerGoalCallback([this](GoalHandle gh) { onGoal(gh); });
    server_.registerCancelCallback([this](GoalHandle gh) { onCancel(gh); });
    server_.start();
    feedback_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / config.feedback_rate),
                                         [this](const ros::WallTimerEvent&) { poll(); });
    updater_.setHardwareID("prec_learner:" + config.runs_dir);
    updater_.add("learner", this, &LearnerNode::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(config.diagnostics_period),
                                     [this](const ros::WallTimerEvent&) { updater_.update(); });
    ROS_INFO(
        "learner: action `learn` ready; runs in %s, default config '%s', pool '%s', "
        "store '%s'",
        config.runs_dir.c_str(), config.config.c_str(), config.pool.c_str(),
        config.labels_db.c_str());
  }

  // Cancels a running goal and waits for the worker (it stops at the next step boundary).
  void shutdown() {
    if (!job_) return;
    job_->cancel = true;
    ROS_INFO("learner: shutting down, stopping run %s at its next step boundary",
             job_->request.run_id.c_str());
    job_->thread.join();
    finish("the learner shut down");
  }

 private:
  void onGoal(GoalHandle gh) {
    const prec_msgs::LearnGoal& g = *gh.getGoal();
    prec_msgs::LearnResult result;
    result.run_id = g.run_id;
    try {
      if (job_)
        throw prec::Error(prec::msg("busy: run ", job_->request.run_id,
                                    " is training (cancel it, or wait for its result)"));
      TrainRequest request = prec::pipeline::learnRequest(config_, goalOf(g), newRunId());
      prec::pipeline::checkRequest(request);
      start(gh, std::move(request));
    } catch (const std::exception& e) {
      ++goals_rejected_;
      last_verdict_ = prec::msg("rejected: ", e.what());
      result.validated = false;
      result.verdict = e.what();
      ROS_WARN("learner: goal rejected: %s", e.what());
      gh.setRejected(result, e.what());
    }
  }

  void onCancel(GoalHandle gh) {
    if (job_ && job_->goal == gh) {
      ROS_INFO("learner: cancel requested for run %s", job_->request.run_id.c_str());
      job_->cancel = true;
    }
  }

  void start(GoalHandle gh, TrainRequest request) {
    gh.setAccepted(request.resume ? "resuming from the run's checkpoints" : "training");
    ROS_INFO("learner: %s run %s (K = %d, %s, config %s)", request.resume ? "resuming" : "starting",
             request.run_id.c_str(), request.k, request.env.c_str(), request.config_path.c_str());
    job_ = std::make_unique<Job>();
    job_->goal = gh;
    job_->request = std::move(request);
    Job* job = job_.get();
    job->thread = std::thread([job] { work(job); });
  }

  static void work(Job* job) {
    std::optional<TrainResult> result;
    std::string error;
    bool cancelled = false;
    try {
      result = prec::pipeline::train(
          job->request,
          [job](const TrainProgress& p) {
            std::lock_guard<std::mutex> lock(job->mutex);
            auto& pending = job->progress;
            if (!pending.empty() && pending.back().stage == p.stage)
              pending.back() = p;
            else
              pending.push_back(p);
          },
          &job->cancel);
    } catch (const prec::Cancelled& e) {
      cancelled = true;
      error = e.what();
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::lock_guard<std::mutex> lock(job->mutex);
    job->result = std::move(result);
    job->error = std::move(error);
    job->cancelled = cancelled;
    job->finished = true;
  }

  // Main thread, at feedback_rate: sends the latest progress, and the outcome once there is one.
  void poll() {
    if (!job_) return;
    std::vector<TrainProgress> pending;
    bool finished;
    {
      std::lock_guard<std::mutex> lock(job_->mutex);
      pending.swap(job_->progress);
      finished = job_->finished;
    }
    for (const TrainProgress* p = pending.data(); p != pending.data() + pending.size(); ++p) {
      job_->last_progress = *p;
      prec_msgs::LearnFeedback f;
      f.stage = p->stage;
      f.cluster = p->cluster;
      f.progress = static_cast<float>(p->progress);
      f.stage_progress = static_cast<float>(p->stage_progress);
      f.objective = p->objective;
      f.eta_seconds = p->eta_seconds;
      f.message = p->message;
      job_->goal.publishFeedback(f);
    }
    if (!finished) return;
    job_->thread.join();
    finish("");
  }

  // Sends the result of the finished job and, for a validated run, publishes its bundle.
  void finish(const std::string& shutdown_reason) {
    std::unique_ptr<Job> job = std::move(job_);
    prec_msgs::LearnResult r;
    r.run_id = job->request.run_id;
    if (job->result) {
      const TrainResult& t = *job->result;
      r.validated = t.validated;
      r.verdict = t.verdict;
      r.bundle_dir = t.bundle_dir;
      if (t.validated) publish(t, job->request.k, &r);
    } else {
      r.validated = false;
      r.verdict = job->cancelled ? prec::msg("cancelled: ", job->error) : job->error;
    }
    last_verdict_ = prec::msg(r.run_id, ": ", r.verdict);
    ROS_INFO("learner: run %s: %s", r.run_id.c_str(), r.verdict.c_str());
    if (r.validated) {
      ++goals_succeeded_;
      job->goal.setSucceeded(r, r.verdict);
    } else if (job->cancelled && shutdown_reason.empty()) {
      job->goal.setCanceled(r, r.verdict);
    } else {
      ++goals_failed_;
      if (!shutdown_reason.empty()) r.verdict = shutdown_reason + ": " + r.verdict;
      job->goal.setAborted(r, r.verdict);
    }
  }

  void publish(const TrainResult& t, int k, prec_msgs::LearnResult* r) {
    try {
      bundle_pub_.publish(bundleMessage(t.bundle_dir));
      assignment_pub_.publish(assignmentMessage(t, k));
      published_bundle_ = t.bundle_dir;
    } catch (const std::exception& e) {
      r->validated = false;
      r->verdict = prec::msg("trained, but the bundle could not be published: ", e.what());
      ROS_ERROR("learner: %s", r->verdict.c_str());
    }
  }

  // "learn-<UTC time>", with a suffix when that directory is taken: a fresh id never resumes.
  std::string newRunId() const {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "learn-%Y%m%d-%H%M%S", &utc);
    std::string id = stamp;
    for (int n = 2; fs::exists(fs::path(config_.runs_dir) / id); ++n) id = prec::msg(stamp, "-", n);
    return id;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    if (job_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "training " + job_->request.run_id);
      stat.add("stage", job_->last_progress.stage);
      stat.add("cluster", job_->last_progress.cluster);
      stat.add("progress", job_->last_progress.progress);
      stat.add("eta_seconds", job_->last_progress.eta_seconds);
      stat.add("message", job_->last_progress.message);
      stat.add("cancel_requested", job_->cancel.load() ? "yes" : "no");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "idle");
    }
    stat.add("last_verdict", last_verdict_);
    stat.add("published_bundle", published_bundle_);
    stat.add("goals_rejected", goals_rejected_);
    stat.add("goals_succeeded", goals_succeeded_);
    stat.add("goals_failed", goals_failed_);
    stat.add("runs_dir", config_.runs_dir);
  }

  prec::pipeline::LearnerConfig config_;
  LearnServer server_;
  ros::Publisher bundle_pub_, assignment_pub_;
  ros::WallTimer feedback_timer_, diag_timer_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<Job> job_;
  std::string last_verdict_, published_bundle_;
  int goals_rejected_ = 0, goals_succeeded_ = 0, goals_failed_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "learner", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<LearnerNode> node;
  try {
    node = std::make_unique<LearnerNode>(nh, readConfig(pnh));
  } catch (const std::exception& e) {
    ROS_FATAL("learner: %s", e.what());
    return 1;
  }
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  try {
    while (ros::ok() && !g_stop) queue->callAvailable(ros::WallDuration(0.05));
  } catch (const std::exception& e) {
    ROS_ERROR("learner: %s", e.what());
  }
  node->shutdown();
  ros::WallDuration(0.2).sleep();  // let the last result leave the socket
  ros::shutdown();
  return 0;
}
