#pragma once
// The typed configs of every pipeline stage, read from one run config (config/paper.yaml or
// a file based on it). Reading them all up front means a bad key fails before any work.
#include "deploy/deploy_config.h"
#include "deploy/gate.h"
#include "learning/baselines/clustering_method.h"
#include "learning/spr.h"
#include "pipeline/snapshot_selection.h"
#include "policy/iql.h"
#include "util/config.h"

namespace prec::pipeline {

struct StageConfigs {
  learning::SprConfig spr;
  learning::ClusteringConfig clustering;  // baselines (em.init), reward heads, leaky EM
  policy::IqlConfig iql;
  SnapshotSelectionConfig snapshot_selection;
  deploy::GateConfig gate;
  deploy::DeployConfig deploy;
};

StageConfigs readStageConfigs(const Config& config);

}  // namespace prec::pipeline
