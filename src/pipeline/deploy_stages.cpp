#include "pipeline/deploy_stages.h"

#include <algorithm>
#include <filesystem>

#include "data/pool.h"
#include "deploy/bundle.h"
#include "deploy/sha256.h"
#include "policy/policy.h"
#include "util/error.h"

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

std::string policyName(int c) { return "policy_" + std::to_string(c) + ".bin"; }
std::string headName(int c) { return "head_" + std::to_string(c) + ".bin"; }
constexpr const char* kEncoderName = "encoder.bin";
constexpr const char* kReportName = "report.md";

}  // namespace

std::vector<int> servedClusters(const std::vector<int>& z, int k, deploy::EmptyClusters mode) {
  std::vector<int> served;
  for (int c = 0; c < k; ++c)
    if (mode == deploy::EmptyClusters::kKeep || !usersOf(z, c).empty()) served.push_back(c);
  return served;
}

deploy::GateResult validateStage(Run& run, learning::Encoder& encoder,
                                 learning::RewardHeads& heads,
                                 const learning::LabelledSegments& heldout, const EmCheckpoint& em,
                                 const std::vector<int>& served) {
  const auto t0 = std::chrono::steady_clock::now();
  checkCancel(run.cancel, "validation");
  const data::Pool& pool = run.pool;
  const auto n = static_cast<Eigen::Index>(pool.size());
  deploy::PoolTransitions transitions{
      Eigen::Map<const Eigen::MatrixXf>(pool.observations.data(), pool.obs_dim, n),
      Eigen::Map<const Eigen::MatrixXf>(pool.actions.data(), pool.act_dim, n)};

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
      g.reward = [&encoder, &heads, c](const Eigen::MatrixXf& states,
                                       const Eigen::MatrixXf& actions) {
        const nn::Matrix features = encoder.encode(states, actions);
        return Eigen::VectorXf(heads.stepRewards(c, features).transpose());
      };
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

std::string bundleStage(Run& run, const deploy::GateResult& gate,
                        const std::vector<int>& served) {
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
    if (std::find(served.begin(), served.end(), g.index) != served.end()) {
      c.policy = deploy::BundleFileRef{policyName(g.index), ""};
      c.head = deploy::BundleFileRef{headName(g.index), ""};
      files.push_back(deploy::BundleFile::copyOf(policyName(g.index), run.dir.policy(g.index).string()));
      files.push_back(deploy::BundleFile::copyOf(headName(g.index), run.dir.heads(g.index).string()));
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
