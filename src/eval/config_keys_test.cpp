// Every config file of the repository through the loaders of the sections it has: a key that
// no loader reads (dead, or a typo that would fall back to nothing) fails here, naming the key
// and the file, and so does a section that has no loader. Links every module (prec_core).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "data/collector_config.h"
#include "deploy/policy_server_config.h"
#include "learning/baselines/clustering_method.h"
#include "learning/leaky_em.h"
#include "learning/prec_plus.h"
#include "learning/reward_heads.h"
#include "learning/reward_models/reward_models_config.h"
#include "learning/spr.h"
#include "pipeline/learner_config.h"
#include "pipeline/snapshot_selection.h"
#include "users/descriptors.h"
#include "users/noise.h"
#include "users/preference_dists.h"
#include "users/scripted_users.h"
#include "users/scripted_users_config.h"
#include "util/config.h"
#include "util/error.h"
#include "world/ars.h"
#include "world/pool_generate.h"
#include "world/sim_config.h"
// Loaders of modules that may not exist yet: their sections fail below until they do.
#if __has_include("policy/iql.h")
#include "policy/iql.h"
#define PREC_HAS_IQL 1
#endif
#if __has_include("eval/welfare.h")
#include "eval/welfare.h"
#define PREC_HAS_EVAL 1
#endif
#if __has_include("deploy/deploy_config.h")
#include "deploy/deploy_config.h"
#define PREC_HAS_DEPLOY 1
#endif
#if __has_include("deploy/gate.h")
#include "deploy/gate.h"
#define PREC_HAS_GATE 1
#endif

namespace prec {
namespace {

namespace fs = std::filesystem;
using Loader = std::function<void(const ConfigSection&)>;
using Loaders = std::map<std::string, Loader>;  // section name -> loader ("*": any section)

const fs::path kConfig = fs::path(PREC_TEST_ROOT) / "config";

// The sections of a run config (config/paper.yaml and the files based on it).
Loaders runConfigLoaders() {
  Loaders l{
      {"spr", [](const ConfigSection& s) { learning::sprConfigFrom(s); }},
      {"reward_heads", [](const ConfigSection& s) { learning::rewardHeadConfigFrom(s); }},
      {"em", [](const ConfigSection& s) { learning::leakyEmConfigFrom(s); }},
      {"baselines", [](const ConfigSection& s) { learning::baselinesConfigFrom(s); }},
      {"prec_plus", [](const ConfigSection& s) { learning::precPlusConfigFrom(s); }},
      {"reward_models", [](const ConfigSection& s) { learning::rewardModelsConfigFrom(s); }},
      {"data", [](const ConfigSection& s) { users::dataConfigFrom(s); }},
      {"noise", [](const ConfigSection& s) { users::noiseConfigFrom(s); }},
      {"snapshot_selection",
       [](const ConfigSection& s) { pipeline::snapshotSelectionConfigFrom(s); }},
  };
#ifdef PREC_HAS_IQL
  l["iql"] = [](const ConfigSection& s) { policy::iqlConfigFrom(s); };
#endif
#ifdef PREC_HAS_EVAL
  l["eval"] = [](const ConfigSection& s) { eval::evalConfigFrom(s); };
#endif
#ifdef PREC_HAS_DEPLOY
  l["deploy"] = [](const ConfigSection& s) { deploy::deployConfigFrom(s); };
#endif
#ifdef PREC_HAS_GATE
  l["gate"] = [](const ConfigSection& s) { deploy::gateConfigFrom(s); };
#endif
  return l;
}

// A config file's loaders, by its name; files without sections (a node's private
// parameters) are read whole with Config::root().
struct FileLoaders {
  Loaders sections;
  Loader root;
};

FileLoaders loadersFor(const fs::path& file) {
  const std::string name = file.filename().string();
  // pools.yaml, and experiments' generator settings named pools_*.yaml.
  if (name == "pools.yaml" || name.rfind("pools_", 0) == 0)
    return {{{"generate", [](const ConfigSection& s) { world::generateConfigFrom(s); }},
             {"*", [](const ConfigSection& s) { world::generatorConfigFrom(s); }}},
            {}};
  if (name == "priors.yaml")
    return {{{"*", [](const ConfigSection& s) { world::arsConfigFrom(s); }}}, {}};
  if (name == "descriptors.yaml")
    return {{{"descriptors", [](const ConfigSection& s) { users::descriptorsConfigFrom(s); }}}, {}};
  if (name == "users.yaml")
    return {{{"preferences", [](const ConfigSection& s) { users::preferencesConfigFrom(s); }}}, {}};
  if (name == "collector.yaml")
    return {{}, [](const ConfigSection& s) { data::collectorConfigFrom(s); }};
  if (name == "sim.yaml") return {{}, [](const ConfigSection& s) { world::simConfigFrom(s); }};
  if (name == "learner.yaml")
    return {{}, [](const ConfigSection& s) { pipeline::learnerConfigFrom(s); }};
  if (name == "policy_server.yaml")
    return {{}, [](const ConfigSection& s) { deploy::policyServerConfigFrom(s); }};
  if (name == "scripted_users.yaml")
    return {{}, [](const ConfigSection& s) { users::scriptedUsersConfigFrom(s); }};
  return {runConfigLoaders(), {}};  // paper.yaml, quick.yaml, ci.yaml, experiments/*
}

// The problems of one file: sections without a loader, loader errors, keys nothing read.
std::vector<std::string> problemsOf(const fs::path& file) {
  std::vector<std::string> out;
  Config config;
  try {
    config = Config::load(file.string());
  } catch (const Error& e) {
    return {e.what()};
  }
  const FileLoaders loaders = loadersFor(file);
  try {
    if (loaders.root) {
      loaders.root(config.root());
    } else {
      for (const std::string& name : config.root().keys()) {
        if (name == "base") continue;
        auto it = loaders.sections.find(name);
        if (it == loaders.sections.end()) it = loaders.sections.find("*");
        if (it == loaders.sections.end()) {
          out.push_back(msg("section '", name, "' has no loader"));
          continue;
        }
        try {
          it->second(config.section(name));
        } catch (const Error& e) {
          out.push_back(e.what());
        }
      }
    }
  } catch (const Error& e) {
    out.push_back(e.what());
  }
  for (const auto& [key, origin] : config.unreadKeys())
    out.push_back(msg("config ", origin, ": ", key, " is read by nothing"));
  return out;
}

std::vector<fs::path> configFiles() {
  std::vector<fs::path> files;
  for (const fs::path& dir : {kConfig, kConfig / "experiments"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ConfigKeys, EveryKeyOfEveryConfigFileIsReadByItsLoader) {
  const std::vector<fs::path> files = configFiles();
  ASSERT_GE(files.size(), 10u) << "config files not found under " << kConfig;
  for (const fs::path& file : files) {
    std::string report;
    for (const std::string& p : problemsOf(file)) report += "\n  " + p;
    EXPECT_TRUE(report.empty()) << file.string() << ":" << report;
  }
}

// The check itself can fail: a dead key, a typo in a section and a section without a loader
// are each reported.
TEST(ConfigKeys, ReportsDeadKeysTyposAndSectionsWithoutALoader) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("prec_keys_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path typo = dir / "typo.yaml";
  std::ofstream(typo) << "spr: {hidden: [4], latent: 2, dropout: 0, predictor_hidden: 4, lr: 1,"
                         " weight_decay: 0, batch: 1, epochs: 1, seed: 0, epoch: 2}\n"
                         "unknown_section: {a: 1}\n";
  const std::vector<std::string> p = problemsOf(typo);
  std::string all;
  for (const std::string& s : p) all += s + "\n";
  EXPECT_NE(all.find("unknown key spr.epoch "), std::string::npos) << all;
  EXPECT_NE(all.find("section 'unknown_section' has no loader"), std::string::npos) << all;
  EXPECT_NE(all.find("unknown_section.a is read by nothing"), std::string::npos) << all;
  fs::remove_all(dir);
}

// A node's private parameters are its config file plus <param> overrides: a bad override is
// refused naming the key and the value.
TEST(ConfigKeys, NodeConfigsRefuseABadValueNamingTheKeyAndTheValue) {
  struct Case {
    std::string file, override_yaml, expected;
  };
  const std::vector<Case> cases = {
      {"collector.yaml", "batch_max_latency_ms: 0", "batch_max_latency_ms: 0 is not >= 1"},
      {"collector.yaml", "queue_size: -3", "queue_size: -3 is not >= 1"},
      {"sim.yaml", "rtf_warn_ratio: 1.5", "rtf_warn_ratio: 1.5 is not in [0, 1]"},
      {"sim.yaml", "tf_queue_size: 0", "tf_queue_size: 0 is not >= 1"},
      {"scripted_users.yaml", "transport: carrier_pigeon",
       "transport: carrier_pigeon is not one of topic, service"},
      {"scripted_users.yaml", "noise: 3", "noise: 3 is not one of 0, 1, 2"},
  };
  for (const Case& c : cases) {
    Config config = Config::load((kConfig / c.file).string());
    config.overlay(Config::parse(c.override_yaml, "override"));
    std::string error;
    try {
      loadersFor(kConfig / c.file).root(config.root());
    } catch (const Error& e) {
      error = e.what();
    }
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << c.file << " with " << c.override_yaml << ": '" << error << "'";
  }
}

}  // namespace
}  // namespace prec
