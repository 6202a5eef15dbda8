#include "suite/plan.h"

#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "data/pool.h"
#include "deploy/sha256.h"
#include "eval/welfare.h"
#include "learning/reward_models/prec_ablations.h"
#include "learning/reward_models/reward_model.h"
#include "learning/spr.h"
#include "pipeline/snapshot_selection.h"
#include "policy/iql.h"
#include "users/scripted_users.h"
#include "util/config.h"
#include "util/error.h"
#include "world/env.h"

namespace prec::suite {

namespace fs = std::filesystem;

namespace {

std::string methodBase(const std::string& name) {
  return name.substr(0, name.find('('));
}

std::string poolPathOf(std::string pattern, const std::string& env) {
  const auto at = pattern.find("{env}");
  if (at != std::string::npos) pattern.replace(at, 5, env);
  return pattern;
}

// What planning needs of one env's pool.
struct PoolFacts {
  std::string path, sha256;
  double transitions = 0;
  int max_steps = 0;  // the env's episode step limit (welfare rollouts run up to it)
};

// The run config of a job: the suite's config, its overrides, then the job's budget and steps.
Config jobConfig(const SuiteConfig& s, int labels_per_user, long iql_steps) {
  Config c = Config::load(s.config);
  c.overlay(Config::parse(s.overrides, s.config + " overrides of the suite"));
  c.overlay(Config::parse(
      msg("{iql: {steps: ", iql_steps, "}, data: {labels_per_user: ", labels_per_user, "}}"),
      "the job's budget and IQL steps"));
  return c;
}

}  // namespace

double PlannedJob::estimatedSeconds() const {
  double sum = 0;
  for (const auto& [stage, s] : estimate) sum += s;
  return sum;
}

double SuitePlan::estimatedSeconds(bool unfinished_only) const {
  double sum = 0;
  for (const PlannedJob& j : jobs)
    if (!unfinished_only || !j.finished) sum += j.estimatedSeconds();
  return sum;
}

int SuitePlan::finishedCount() const {
  int n = 0;
  for (const PlannedJob& j : jobs) n += j.finished;
  return n;
}

int expectedRewards(const std::string& method, int users) {
  const std::string base = methodBase(method);
  if (base == "Pooled" || base == "RLDHP") return 1;
  if (base == "PREC" || learning::isPrecAblation(base))
    return std::stoi(method.substr(method.find('(') + 1));
  return users;
}

SuitePlan planSuite(const std::string& suite_path, const std::string& out_dir) {
  SuitePlan plan;
  plan.config = loadSuiteConfig(suite_path);
  plan.out_dir = out_dir;
  const SuiteConfig& s = plan.config;
  plan.costs = stageCostsConfigFrom(Config::load(s.stage_costs).section("stage_costs"));
  const std::string descriptors = Config::load(s.descriptors).dump();
  const std::string users = Config::load(s.users).dump();
  std::map<std::string, PoolFacts> pools;
  for (const std::string& env : s.envs) {
    PoolFacts f;
    f.path = poolPathOf(s.pools, env);
    if (!fs::exists(f.path))
      throw Error(msg("suite ", suite_path, ": suite.pools: ", f.path, " (env '", env,
                      "') does not exist"));
    f.sha256 = deploy::sha256FileHex(f.path);
    const data::Pool pool = data::loadPool(f.path);
    if (pool.env != env)
      throw Error(msg("suite ", suite_path, ": suite.pools: ", f.path, " holds env '", pool.env,
                      "', not '", env, "'"));
    f.transitions = double(pool.size());
    f.max_steps = world::makeEnv(env)->maxSteps();
    pools[env] = f;
  }
  const std::string code = data::codeVersion();
  std::set<std::string> spr_keys;
  for (const std::string& method : s.methods)
    for (const std::string& env : s.envs)
      for (int budget : s.labels_per_user.at(env))
        for (long steps : s.iql_steps) {
          // The typed configs, read now so a bad key fails before any job runs.
          const Config config = jobConfig(s, budget, steps);
          const learning::RewardModelConfig rmc = learning::rewardModelConfigFrom(config);
          try {
            learning::makeRewardModel(method, rmc);
          } catch (const Error& e) {
            throw Error(msg("suite ", suite_path, ": suite.methods: ", e.what()));
          }
          const learning::SprConfig spr = learning::sprConfigFrom(config.section("spr"));
          spr.validate();
          const policy::IqlConfig iql = policy::iqlConfigFrom(config.section("iql"));
          iql.validate();
          const eval::EvalConfig ec = eval::evalConfigFrom(config.section("eval"));
          const pipeline::SnapshotSelectionConfig sel =
              pipeline::snapshotSelectionConfigFrom(config.section("snapshot_selection"));
          const double selection_rollouts =
              sel.enabled()
                  ? double(pipeline::candidateSteps(steps, sel.every).size()) * sel.episodes
                  : 0.0;
          const users::DataConfig data = users::dataConfigFrom(config.section("data"));
          const auto fit_cost = plan.costs.fit_per_label_epoch.find(methodBase(method));
          if (fit_cost == plan.costs.fit_per_label_epoch.end())
            throw Error(msg("config ", s.stage_costs, ": stage_costs.fit_per_label_epoch: has no '",
                            methodBase(method), "'"));
          const PoolFacts& pool = pools.at(env);
          const double labels = double(data.users) * budget;
          const double rewards = expectedRewards(method, data.users);
          const std::string config_yaml = config.dump();
          for (const std::string& dist : s.dists)
            for (std::uint64_t seed : s.seeds)
              for (int noise : s.noise) {
                PlannedJob j;
                j.inputs.job = {method, env, dist, seed, noise, budget, steps};
                j.inputs.pool_path = pool.path;
                j.inputs.pool_sha256 = pool.sha256;
                j.inputs.config_yaml = config_yaml;
                j.inputs.descriptors_yaml = descriptors;
                j.inputs.users_yaml = users;
                j.inputs.code_version = code;
                j.id = jobId(j.inputs);
                j.paths = {(fs::path(out_dir) / "jobs" / j.id).string(),
                           (fs::path(out_dir) / "cache").string()};
                j.finished = jobFinished(j.paths.job_dir);
                const StageCostsConfig& c = plan.costs;
                j.estimate["labels"] = labels / 1000 * c.labels_per_1k_labels;
                j.estimate["spr"] =
                    spr_keys.insert(sprCacheKey(j.inputs)).second
                        ? spr.epochs * pool.transitions / 1000 * c.spr_per_epoch_1k_transitions
                        : 0.0;
                j.estimate["fit"] =
                    labels * fitEpochs(method, rmc) * fit_cost->second +
                    rewards * pool.transitions / 1000 * c.relabel_per_1k_transitions;
                // Snapshot selection's rollouts count as IQL; an upper bound like the welfare's.
                j.estimate["iql"] = rewards * (double(steps) * c.iql_per_step +
                                               selection_rollouts * pool.max_steps / 1000.0 *
                                                   c.rollout_per_1k_steps);
                // An upper bound: every episode runs the env's whole step budget.
                j.estimate["welfare"] = rewards * ec.rollout_episodes * pool.max_steps / 1000.0 *
                                        c.rollout_per_1k_steps;
                plan.jobs.push_back(std::move(j));
              }
        }
  return plan;
}

std::string measuredCostsYaml(const std::vector<JobResult>& finished,
                              const std::string& measured_on) {
  std::map<std::string, double> seconds, work;
  std::map<std::string, std::pair<double, double>> fit;  // method -> (seconds, label-epochs)
  for (const JobResult& r : finished) {
    auto sec = [&](const char* k) {
      const auto it = r.stage_seconds.find(k);
      return it == r.stage_seconds.end() ? 0.0 : it->second;
    };
    auto amount = [&](const char* k) {
      const auto it = r.work.find(k);
      return it == r.work.end() ? 0.0 : it->second;
    };
    for (const auto& [stage, unit] :
         std::map<std::string, std::string>{{"labels", "labels"},
                                            {"spr", "spr_epoch_transitions"},
                                            {"relabel", "relabel_transitions"},
                                            {"iql", "iql_steps"},
                                            {"welfare", "rollout_steps"}}) {
      if (amount(unit.c_str()) <= 0) continue;
      seconds[stage] += sec(stage.c_str());
      work[stage] += amount(unit.c_str());
    }
    if (amount("fit_label_epochs") > 0) {
      auto& f = fit[methodBase(r.job.method)];
      f.first += sec("fit");
      f.second += amount("fit_label_epochs");
    }
  }
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "stage_costs" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "measured_on" << YAML::Value << measured_on;
  auto per = [&](const char* key, const std::string& stage, double unit) {
    if (work[stage] > 0)
      e << YAML::Key << key << YAML::Value << seconds[stage] / work[stage] * unit;
  };
  per("labels_per_1k_labels", "labels", 1000);
  per("spr_per_epoch_1k_transitions", "spr", 1000);
  e << YAML::Key << "fit_per_label_epoch" << YAML::Value << YAML::BeginMap;
  for (const auto& [m, f] : fit) e << YAML::Key << m << YAML::Value << f.first / f.second;
  e << YAML::EndMap;
  per("relabel_per_1k_transitions", "relabel", 1000);
  per("iql_per_step", "iql", 1);
  per("rollout_per_1k_steps", "welfare", 1000);
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace prec::suite
