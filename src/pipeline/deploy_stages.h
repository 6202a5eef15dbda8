#pragma once
// The pipeline's last stages: snapshot selection (which IQL candidate each cluster serves), the
// validation gate over every served cluster, and the signed bundle that carries the policies,
// the reward heads, the encoder and the report.
// The learner never sees ground truth, so the signed report holds no welfare figures:
// `prec eval welfare RUN` computes them on the evaluation side.
#include <string>
#include <vector>

#include "deploy/deploy_config.h"
#include "deploy/gate.h"
#include "learning/labelled_segments.h"
#include "learning/reward_heads.h"
#include "learning/spr.h"
#include "pipeline/em_checkpoint.h"
#include "pipeline/run_context.h"

namespace prec::pipeline {

// The clusters that get a policy: every cluster with users, and the empty ones too when the
// deployer keeps them (deploy.empty_clusters: keep).
std::vector<int> servedClusters(const std::vector<int>& z, int k, deploy::EmptyClusters mode);

// A cluster with users whose policy failed the gate, under deploy.failed_clusters: withhold:
// the bundle carries its head but no policy.
bool isWithheld(const deploy::ClusterGateResult& g, deploy::FailedClusters mode);

// Scores every candidate snapshot of each served cluster on the selection episodes, writes the
// scores (run.dir.selection(c)) and copies the chosen one to run.dir.policy(c).
void selectStage(Run& run, learning::Encoder& encoder, learning::RewardHeads& heads,
                 const std::vector<int>& served);

// Runs the gate on the trained policies of `served` (run.dir.policy(c)) and writes the report.
deploy::GateResult validateStage(Run& run, learning::Encoder& encoder, learning::RewardHeads& heads,
                                 const learning::LabelledSegments& heldout, const EmCheckpoint& em,
                                 const std::vector<int>& served);

// Writes and signs run.dir.bundle(); returns its path.
std::string bundleStage(Run& run, const deploy::GateResult& gate, const std::vector<int>& served);

}  // namespace prec::pipeline
