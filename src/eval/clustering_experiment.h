#pragma once
// The seed's Table 1 experiment: for every env x preference distribution x seed, sample
// scripted users on the committed pool, cache the frozen SPR features of their labelled
// segments once, run every clustering method at every K, and score the assignment with SH
// and CH in the ground-truth weight space. One JSON per run (users' w, assignment, scores,
// method diagnostics) under <out>/runs/; a run whose JSON exists is read back, not redone.
#include <cstdint>
#include <string>
#include <vector>

#include "util/config.h"

namespace prec::eval {

struct ClusteringExperimentConfig {
  std::vector<std::string> envs;
  std::vector<std::string> dists;
  std::vector<int> ks;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> methods;  // registry names
  // The run config (config/paper.yaml keys): spr, baselines, reward_heads, em, data and noise
  // all come from it.
  Config config;
  Config descriptors;        // config/descriptors.yaml
  Config users;              // config/users.yaml (preference distributions)
  std::string pool_pattern;  // {env} is replaced by the env name
  std::string out_dir;
  int noise_level = 0;
  bool progress = true;
};

struct RunScore {
  std::string env, dist, method;
  std::uint64_t seed = 0;
  int k = 0;
  double sh = 0, ch = 0;  // 0 when fewer than 2 clusters were used (metric undefined)
  int non_empty = 0;
  bool defined = true;
  double seconds = 0;
};

std::vector<RunScore> runClusteringExperiment(const ClusteringExperimentConfig& spec);

// Markdown tables: Table 1 (mean over envs, dists and seeds) and the per-env table. The best
// mean per column and every method whose paired two-sided Wilcoxon p >= 0.05 against it are
// bold; pairs are the (env, dist, seed) runs (per env: the (dist, seed) runs). A last table
// gives the mean number of non-empty clusters per method and K.
std::string table1Markdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks);
std::string perEnvMarkdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks);

}  // namespace prec::eval
