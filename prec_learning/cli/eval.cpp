// `prec eval clustering`: the seed's Table 1 (src/eval/clustering_experiment). Thin: flags,
// printing and writing the tables.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "command.h"
#include "deploy/bundle.h"
#include "eval/clustering_experiment.h"
#include "eval/run_welfare.h"
#include "learning/baselines/clustering_method.h"
#include "learning/heldout.h"
#include "pipeline/run_dir.h"
#include "robots/robot_info.h"
#include "users/preference_dists.h"
#include "util/config.h"
#include "util/error.h"

namespace prec::cli {
namespace {

const char* kUsage =
    "usage: prec eval welfare RUN_DIR --truth LABELS.h5 [--seed 0] [--config FILE]\n"
    "          [--config-dir DIR] [--out RUN_DIR/welfare.md] [--withheld]\n"
    "  rolls out every served policy of RUN_DIR/bundle and scores each scripted user of\n"
    "  LABELS.h5 (its ground_truth/w) under the policy serving them\n"
    "  --withheld    also roll out each withheld cluster's policy (RUN_DIR/iql/policy_<k>.bin)\n"
    "                and report what its users would have got (counterfactual, apart)\n"
    "usage: prec eval clustering [--envs all|hopper,...] [--dists all|three_groups,...]\n"
    "          [--k 2,3,5] [--seeds 0,1,2] [--methods all|PREC,...] [--config FILE]\n"
    "          [--config-dir DIR] [--pools PATTERN] [--noise 0] [--heldout-share 0]\n"
    "          [--out results/clustering] [--finished-only] [--table-suffix NAME]\n"
    "  --config      run config: spr, baselines, reward_heads, em, data and noise all come\n"
    "                from it (default DIR/paper.yaml)\n"
    "  --config-dir  descriptors.yaml and users.yaml (default ./config, then the installed\n"
    "                share/prec/config)\n"
    "  --pools       pool files, {env} replaced (default data/pools/{env}.h5 beside DIR)\n"
    "  --heldout-share S  hold out a seeded share S of each user's labels before clustering\n"
    "                and report each partition's held-out label accuracy (0: every label\n"
    "                clusters, the seed's protocol; runs of another share go in another --out)\n"
    "  finished runs (JSON under OUT/runs/) are read back, not redone; the others are computed\n"
    "  --finished-only  tables from finished runs only: a missing run is an error naming it\n"
    "  --table-suffix NAME  write OUT/table1_NAME.md and OUT/per_env_NAME.md (letters, digits,\n"
    "                '_' and '-'), leaving OUT/table1.md and OUT/per_env.md as they are: for\n"
    "                a table over some of OUT's runs (one K, some seeds) beside the full one\n";

template <typename T>
std::vector<T> numbers(const std::string& flag, const std::string& s) {
  std::vector<T> out;
  for (const std::string& item : splitList(s)) {
    try {
      std::size_t used = 0;
      const long long v = std::stoll(item, &used);
      if (used != item.size() || v < 0) throw std::invalid_argument(item);
      out.push_back(static_cast<T>(v));
    } catch (const std::exception&) {
      throw Error(msg("flag --", flag, ": '", item, "' is not a non-negative integer"));
    }
  }
  return out;
}

// "" for the default table names, else "_NAME"; NAME must stay one plain file-name part.
std::string tableSuffix(const std::string& name) {
  if (name.empty()) return "";
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
      throw Error(
          msg("flag --table-suffix: '", name, "' may hold only letters, digits, '_' and '-'"));
  return "_" + name;
}

// `prec eval welfare RUN --truth LABELS`: what each scripted user gets from the run's bundle.
int runWelfare(const std::vector<std::string>& args) {
  const Flags f(args, 2, {"truth", "config", "config-dir", "seed", "out", "withheld"});
  if (f.positional().size() != 1) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string run_dir = f.positional()[0];
  const std::string truth = f.require("truth");
  const std::string dir = configDir(f);
  const Config paper = Config::load(configFile(f, "config", "paper.yaml"));
  const eval::EvalConfig ec = eval::evalConfigFrom(paper.section("eval"));
  const auto seed = static_cast<std::uint64_t>(f.getInt("seed", 0));
  const std::string out = f.get("out", run_dir + "/welfare.md");
  const bool withheld = f.has("withheld");
  f.rejectUnknown();
  const std::string bundle = run_dir + "/bundle";
  const deploy::Manifest manifest =
      deploy::manifestFromJson(pipeline::readText(bundle + "/" + deploy::kManifestFileName));
  const std::string env = manifest.env;
  std::map<int, std::string> withheld_policies;
  if (withheld)
    for (const deploy::ClusterManifest& c : manifest.clusters) {
      if (!c.withheld) continue;
      const std::string file = pipeline::RunDir(run_dir).policy(c.index).string();
      if (!std::filesystem::exists(file))
        throw Error(msg("--withheld: cluster ", c.index, "'s policy ", file, " is missing"));
      withheld_policies[c.index] = file;
    }
  const users::DescriptorConfig desc = users::descriptorConfig(
      users::descriptorsConfigFrom(Config::load(dir + "/descriptors.yaml").section("descriptors")),
      env);
  const eval::RunWelfare w =
      eval::evaluateRunWelfare(bundle, truth, ec, desc, seed, withheld_policies);
  std::string command = "prec eval welfare " + run_dir + " --truth " + truth;
  if (withheld) command += " --withheld";
  const std::string md = eval::welfareMarkdown(w, command);
  std::fputs(md.c_str(), stdout);
  std::ofstream(out) << md;
  std::printf("written to %s\n", out.c_str());
  return 0;
}

int runEval(const std::vector<std::string>& args) {
  if (args.size() >= 2 && args[1] == "welfare") return runWelfare(args);
  if (args.size() < 2 || args[1] != "clustering") {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const Flags f(args, 2,
                {"envs", "dists", "k", "seeds", "methods", "config", "config-dir", "pools", "noise",
                 "heldout-share", "out", "finished-only", "table-suffix"});
  const std::string suffix = tableSuffix(f.get("table-suffix", ""));
  eval::ClusteringExperimentConfig spec;
  const std::string envs = f.get("envs", "all");
  spec.envs = envs == "all" ? robots::robotNames() : splitList(envs);
  const std::string dists = f.get("dists", "all");
  spec.dists = dists == "all" ? users::distNames() : splitList(dists);
  spec.ks = numbers<int>("k", f.get("k", "2,3,5"));
  spec.seeds = numbers<std::uint64_t>("seeds", f.get("seeds", "0,1,2"));
  const std::string methods = f.get("methods", "all");
  spec.methods = methods == "all" ? learning::clusteringMethodNames() : splitList(methods);
  const std::string dir = configDir(f);
  spec.config = Config::load(configFile(f, "config", "paper.yaml"));
  spec.descriptors = Config::load(dir + "/descriptors.yaml");
  spec.users = Config::load(dir + "/users.yaml");
  spec.pool_pattern = f.get("pools", projectDir(dir) + "/data/pools/{env}.h5");
  spec.out_dir = f.get("out", "results/clustering");
  spec.noise_level = static_cast<int>(f.getInt("noise", 0));
  spec.heldout_share = f.getDouble("heldout-share", 0);
  learning::heldOutCount(0, spec.heldout_share);  // names heldout_share when outside [0, 1)
  spec.finished_runs_only = f.has("finished-only");
  const learning::ClusteringConfig methods_config = learning::clusteringConfigFrom(spec.config);
  for (const auto& m : spec.methods) learning::makeClusteringMethod(m, methods_config);  // names

  const auto runs = eval::runClusteringExperiment(spec);
  const std::string t1 = eval::table1Markdown(runs, spec.methods, spec.ks);
  const std::string per_env = eval::perEnvMarkdown(runs, spec.methods, spec.ks);
  std::printf("## Table 1 (mean over envs)\n\n%s\n## Per env\n%s", t1.c_str(), per_env.c_str());
  // The files say which runs they cover: a call over a subset of OUT's runs replaces them,
  // unless --table-suffix gives the subset its own names.
  const std::string made_by = "Made by `" + commandLine(args) + "`\n\n";
  std::filesystem::create_directories(spec.out_dir);
  std::ofstream(spec.out_dir + "/table1" + suffix + ".md") << made_by << t1;
  std::ofstream(spec.out_dir + "/per_env" + suffix + ".md") << made_by << per_env;
  return 0;
}

const bool kRegistered = registerCommand(
    {"eval", "Table 1 (eval clustering); what each user gets from a run (eval welfare)", &runEval,
     kUsage});

}  // namespace
}  // namespace prec::cli
