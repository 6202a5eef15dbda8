#include "pipeline/deploy_stages.h"

#include <algorithm>
#include <filesystem>
#include <mutex>

#include <nlohmann/json.hpp>

#include "data/pool.h"
#include "deploy/bundle.h"
#include "deploy/sha256.h"
#include "policy/policy.h"
#include "util/error.h"
#include "world/rollout_workers.h"

namespace prec::pipeline {

namespace fs = std::filesystem;

namespace {

std::vector<int> usersOf(const std::vector<int>& z, int c) {
  std::vector<int> rows;
  for (std::size_t i = 0; i < z.size(); ++i)
    if (z[i] == c) rows.push_back(static_cast<int>(i));
  return rows;
}

std::vector<std::string> userIds(const EmCheckpoint& em, const std::vector<int>& rows) {
  std::vector<std::string> ids;
  for (int i : rows) ids.push_back(em.user_ids[i]);
  return ids;
}

// Rollout threads of snapshot selection: the two cores.
constexpr int kSelectionThreads = 2;

std::string policyName(int c) {
  return "policy_" + std::to_string(c) + ".bin";
}
std::string headName(int c) {
  return "head_" + std::to_string(c) + ".bin";
}
constexpr const char* kEncoderName = "encoder.bin";
constexpr const char* kReportName = "report.md";

// Cluster c's learned per-step reward: the mean logit of its head ensemble on the frozen
// encoder's features of each (state, action) column.
deploy::ClusterRewardFn clusterReward(learning::Encoder& encoder, learning::RewardHeads& heads,
                                      int c) {
  return [&encoder, &heads, c](const Eigen::MatrixXf& states, const Eigen::MatrixXf& actions) {
    const nn::Matrix features = encoder.encode(states, actions);
    return Eigen::VectorXf(heads.stepRewards(c, features).transpose());
  };
}

nlohmann::ordered_json scoreJson(const SnapshotScore& s) {
  return {{"step", s.step},
          {"ended_early", s.ended_early},
          {"episodes", s.episodes},
          {"reward_per_step", s.reward_per_step}};
}

}  // namespace

bool isWithheld(const deploy::ClusterGateResult& g, deploy::FailedClusters mode) {
  return mode == deploy::FailedClusters::kWithhold && !g.empty && !g.validation.passed;
}

std::vector<int> servedClusters(const std::vector<int>& z, int k, deploy::EmptyClusters mode) {
  std::vector<int> served;
  for (int c = 0; c < k; ++c)
    if (mode == deploy::EmptyClusters::kKeep || !usersOf(z, c).empty()) served.push_back(c);
  return served;
}

void selectStage(Run& run, learning::Encoder& encoder, learning::RewardHeads& heads,
                 const std::vector<int>& served) {
  const auto t0 = std::chrono::steady_clock::now();
  const SnapshotSelectionConfig& config = run.cfg.snapshot_selection;
  const std::vector<long> steps = candidateSteps(run.cfg.iql.steps, config.every);
  world::RolloutWorkers workers(kSelectionThreads);
  for (std::size_t i = 0; i < served.size(); ++i) {
    const int c = served[i];
    if (fs::exists(run.dir.policy(c))) continue;  // chosen before a resume
    checkCancel(run.cancel, msg("snapshot selection of cluster ", c));
    const deploy::ClusterRewardFn reward = clusterReward(encoder, heads, c);
    // Rollouts on the workers (each candidate its own policy and env); the rewards after, on
    // this thread, since the encoder and heads reuse their workspaces.
    std::vector<std::vector<world::RolloutEpisode>> episodes(steps.size());
    std::exception_ptr failure;
    std::mutex failure_mutex;
    workers.run(static_cast<int>(steps.size()), [&](int j, int) {
      try {
        policy::Policy candidate = policy::Policy::load(run.dir.snapshot(c, steps[j]).string());
        episodes[j] = selectionEpisodes(run.request.env, candidate, config);
      } catch (...) {  // a worker thread must not throw: rethrown below
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    });
    if (failure) std::rethrow_exception(failure);
    std::vector<SnapshotScore> scores;
    for (std::size_t j = 0; j < steps.size(); ++j)
      scores.push_back(scoreEpisodes(steps[j], episodes[j], reward));
    const std::size_t chosen = chooseSnapshot(scores, run.cfg.gate.max_termination_rate);
    nlohmann::ordered_json j{{"chosen_step", scores[chosen].step},
                             {"max_early_rate", run.cfg.gate.max_termination_rate},
                             {"candidates", nlohmann::ordered_json::array()}};
    for (const SnapshotScore& s : scores) j["candidates"].push_back(scoreJson(s));
    writeTextAtomically(run.dir.selection(c), j.dump(1) + "\n");
    writeAtomically(run.dir.policy(c), [&](const std::string& tmp) {
      fs::copy_file(run.dir.snapshot(c, scores[chosen].step), tmp,
                    fs::copy_options::overwrite_existing);
    });
    run.progress.report(
        "select", c, 0.985, double(i + 1) / double(served.size()), 0,
        msg("cluster ", c, ": step ", scores[chosen].step, " (", scores[chosen].ended_early, " of ",
            scores[chosen].episodes, " selection episodes ended early)"));
  }
  run.timer.add("select", secondsSince(t0));
}

deploy::GateResult validateStage(Run& run, learning::Encoder& encoder, learning::RewardHeads& heads,
                                 const learning::LabelledSegments& heldout, const EmCheckpoint& em,
                                 const std::vector<int>& served) {
  const auto t0 = std::chrono::steady_clock::now();
  checkCancel(run.cancel, "validation");
  const deploy::PoolTransitions transitions = deploy::poolTransitions(run.pool);

  // One Policy per served cluster, kept alive for the callbacks (act() reuses a workspace).
  std::vector<policy::Policy> policies(run.request.k);
  std::vector<deploy::GateCluster> clusters;
  for (int c = 0; c < run.request.k; ++c) {
    deploy::GateCluster g;
    g.index = c;
    const std::vector<int> rows = usersOf(em.result.z, c);
    g.users = userIds(em, rows);
    if (std::find(served.begin(), served.end(), c) != served.end()) {
      policies[c] = policy::Policy::load(run.dir.policy(c).string());
      policy::Policy* p = &policies[c];
      g.policy_batch = [p](const Eigen::MatrixXf& states, Eigen::MatrixXf& actions) {
        actions.resize(p->actDim(), states.cols());
        p->actBatch(states, actions);
      };
      g.policy_act = [p](const float* obs, float* action) { p->act(obs, action); };
      g.reward = clusterReward(encoder, heads, c);
      g.heldout = learning::heldOutAccuracy(heads, c, heldout, rows);
    }
    clusters.push_back(std::move(g));
  }
  deploy::GateResult result = deploy::runGate(run.cfg.gate, run.request.env, transitions, clusters);
  writeTextAtomically(run.dir.report(), deploy::validationReport(run.cfg.gate, result));
  run.progress.report("validate", -1, 0.99, 1.0, result.passed ? 1 : 0,
                      result.passed ? "every served cluster passed" : "a cluster failed the gate");
  run.timer.add("validate", secondsSince(t0));
  return result;
}

std::string bundleStage(Run& run, const deploy::GateResult& gate, const std::vector<int>& served) {
  const auto t0 = std::chrono::steady_clock::now();
  deploy::Manifest m;
  m.run_id = run.run_id;
  m.k = run.request.k;
  m.env = run.request.env;
  m.config_text = readText(run.dir.config());
  m.pool_sha256 = deploy::sha256FileHex(run.request.pool_path);
  m.labels_sha256 = deploy::sha256FileHex(run.dir.labels().string());
  m.code_version = data::codeVersion();
  m.seeds = {{"spr", run.cfg.spr.seed},
             {"em", run.cfg.clustering.em.seed},
             {"iql", run.cfg.iql.seed},
             {"gate_rollouts", run.cfg.gate.rollout_seed}};
  std::vector<deploy::BundleFile> files;
  files.push_back(deploy::BundleFile::copyOf(kEncoderName, run.dir.encoder().string()));
  m.encoder = deploy::BundleFileRef{kEncoderName, ""};
  for (const deploy::ClusterGateResult& g : gate.clusters) {
    deploy::ClusterManifest c;
    c.index = g.index;
    c.users = g.users;
    c.empty = g.empty;
    c.validation = g.validation;
    c.withheld = isWithheld(g, run.cfg.deploy.failed_clusters);
    if (std::find(served.begin(), served.end(), g.index) != served.end()) {
      // A withheld cluster keeps its head, so the server can still tell its users apart.
      c.head = deploy::BundleFileRef{headName(g.index), ""};
      files.push_back(
          deploy::BundleFile::copyOf(headName(g.index), run.dir.heads(g.index).string()));
      if (!c.withheld) {
        c.policy = deploy::BundleFileRef{policyName(g.index), ""};
        files.push_back(
            deploy::BundleFile::copyOf(policyName(g.index), run.dir.policy(g.index).string()));
      }
    }
    m.clusters.push_back(std::move(c));
  }
  m.report = deploy::BundleFileRef{kReportName, ""};
  files.push_back(deploy::BundleFile::copyOf(kReportName, run.dir.report().string()));
  deploy::writeBundle(run.dir.bundle().string(), m, files, run.cfg.deploy.signing_key);
  run.progress.report("bundle", -1, 1.0, 1.0, 0, "signed bundle written");
  run.timer.add("bundle", secondsSince(t0));
  return run.dir.bundle().string();
}

}  // namespace prec::pipeline
