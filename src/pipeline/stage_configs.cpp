#include "pipeline/stage_configs.h"

namespace prec::pipeline {

StageConfigs readStageConfigs(const Config& config) {
  StageConfigs c;
  c.spr = learning::sprConfigFrom(config.section("spr"));
  c.spr.validate();
  c.clustering = learning::clusteringConfigFrom(config);
  c.iql = policy::iqlConfigFrom(config.section("iql"));
  c.iql.validate();
  c.snapshot_selection = snapshotSelectionConfigFrom(config.section("snapshot_selection"));
  c.gate = deploy::gateConfigFrom(config.section("gate"));
  c.deploy = deploy::deployConfigFrom(config.section("deploy"));
  return c;
}

}  // namespace prec::pipeline
