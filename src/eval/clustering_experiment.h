#pragma once
// The seed's Table 1 experiment: for every env x preference distribution x seed, sample
// scripted users on the committed pool, cache the frozen SPR features of their labelled
// segments once, run every clustering method at every K, and score the assignment with SH
// and CH in the ground-truth weight space. One JSON per run (users' w, assignment, scores,
// method diagnostics) under <out>/runs/; a run whose JSON exists is read back, not redone.
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace prec::eval {

struct ClusteringExperimentSpec {
  std::vector<std::string> envs;
  std::vector<std::string> dists;
  std::vector<int> ks;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> methods;  // registry names
  YAML::Node config;                 // merged config (paper.yaml keys)
  std::string config_path;           // the file it came from (for the spr: section)
  std::string pool_pattern = "data/pools/{env}.h5";
  std::string out_dir = "results/clustering";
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

std::vector<RunScore> runClusteringExperiment(const ClusteringExperimentSpec& spec);

// Markdown tables: Table 1 (mean over envs, dists and seeds) and the per-env table. The best
// mean per column and every method whose paired two-sided Wilcoxon p >= 0.05 against it are
// bold; pairs are the (env, dist, seed) runs (per env: the (dist, seed) runs). A last table
// gives the mean number of non-empty clusters per method and K.
std::string table1Markdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks);
std::string perEnvMarkdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks);

}  // namespace prec::eval
