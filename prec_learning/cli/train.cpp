// `prec train`: the whole learner (SPR -> leaky EM -> relabel -> IQL per cluster -> validation
// -> signed bundle) into a run directory, with a progress bar per stage; `--resume` continues
// a stopped run from its checkpoints. Thin: flags in, pipeline::train, a summary out.
#include <cstdio>
#include <map>
#include <memory>

#include "command.h"
#include "pipeline/train.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec train --env E --k K --pool FILE (--labels FILE.h5 | --labels-db FILE.db)\n"
    "                  --out runs/ID [--config config/paper.yaml] [--set YAML] [--quiet]\n"
    "       prec train --resume runs/ID [--quiet]\n"
    "  --config   run config (default config/paper.yaml)\n"
    "  --set      inline YAML overrides, e.g. '{iql: {steps: 2000}}'\n"
    "  --resume   continue a stopped run with the request stored in its directory\n";

// One bar per stage (and per IQL cluster), created when the stage first reports.
class StageBars {
 public:
  explicit StageBars(bool enabled) : enabled_(enabled) {}
  void update(const pipeline::TrainProgress& p) {
    const std::string key = p.cluster >= 0 ? msg(p.stage, " ", p.cluster) : p.stage;
    auto it = bars_.find(key);
    if (it == bars_.end())
      it = bars_.emplace(key, std::make_unique<ProgressBar>(key, kTicks, enabled_)).first;
    it->second->setNote(p.message);
    it->second->set(static_cast<std::uint64_t>(p.stage_progress * kTicks));
    if (p.stage_progress >= 1.0) it->second->finish();
  }

 private:
  static constexpr std::uint64_t kTicks = 1000;
  bool enabled_;
  std::map<std::string, std::unique_ptr<ProgressBar>> bars_;
};

pipeline::TrainRequest requestFromFlags(const Flags& f) {
  pipeline::TrainRequest r;
  if (f.has("resume")) {
    r = pipeline::storedRequest(f.require("resume"));
    r.resume = true;
    return r;
  }
  r.env = f.require("env");
  r.k = static_cast<int>(f.getInt("k", 0));
  r.pool_path = f.require("pool");
  r.labels_path = f.get("labels", "");
  r.labels_db = f.get("labels-db", "");
  r.run_dir = f.require("out");
  r.config_path = f.get("config", "config/paper.yaml");
  r.config_yaml = f.get("set", "");
  return r;
}

int runTrain(const std::vector<std::string>& args) {
  const Flags f(args);
  const bool quiet = f.has("quiet");
  pipeline::TrainRequest request = requestFromFlags(f);
  f.rejectUnknown();
  StageBars bars(!quiet);
  const pipeline::TrainResult result =
      pipeline::train(request, [&](const pipeline::TrainProgress& p) { bars.update(p); });
  std::printf("run %s: %s\n", result.run_id.c_str(), result.verdict.c_str());
  for (const pipeline::ClusterOutcome& c : result.clusters)
    std::printf("  cluster %d: %zu users%s, %s\n", c.cluster, c.users.size(),
                c.empty ? " (empty)" : "",
                c.validated  ? "validated"
                : c.withheld ? ("withheld, NOT validated: " + c.failed_check).c_str()
                             : ("NOT validated: " + c.failed_check).c_str());
  if (!result.bundle_dir.empty()) std::printf("bundle: %s\n", result.bundle_dir.c_str());
  std::printf("wall time per stage (s, summed over resumes):");
  for (const auto& [stage, s] : result.stage_seconds) std::printf("  %s %.1f", stage.c_str(), s);
  std::printf("\n");
  return result.validated ? 0 : 1;
}

const bool kRegistered = registerCommand(
    {"train", "train K validated, signed cluster policies (SPR, leaky EM, IQL, gate, bundle)",
     &runTrain, kUsage});

}  // namespace
}  // namespace prec::cli
