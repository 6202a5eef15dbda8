#pragma once
// The seed's Table 1 experiment: for every env x preference distribution x seed, sample
// scripted users on the committed pool, cache the frozen SPR features of their labelled
// segments once, run every clustering method at every K, and score the assignment with SH
// and CH in the ground-truth weight space. Next to that seed-style SH: the all-K SH (every
// empty cluster filled with the method's worst-explained users, as K deployed policies would
// serve them) and the attainable SH bound on the same users (eval/silhouette_bound.h); with a
// held-out share, also the held-out label accuracy of each user's cluster head, the figure a
// deployer can see without ground truth.
// One JSON per run (users' w, assignments, scores, bounds, method diagnostics) under
// <out>/runs/; a run whose JSON exists is read back, not redone.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "learning/labelled_segments.h"
#include "learning/leaky_em.h"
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
  // Share of each user's labels held out before clustering (seeded, learning::splitHeldOut);
  // every method then clusters on the rest, and each run reports the held-out accuracy of its
  // partition (learning::partitionHeldOutAccuracy, as many head epochs as a whole leaky-EM run). 0,
  // the seed's protocol: every label is used and there is no held-out accuracy.
  double heldout_share = 0;
  // Read finished runs only: a run missing from OUT/runs is an error (naming it and how many
  // are missing) instead of being computed, so a tables call cannot start hours of work.
  bool finished_runs_only = false;
  bool progress = true;
};

struct RunScore {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  std::string env, dist, method;
  std::uint64_t seed = 0;
  int k = 0;
  // Seed-style: the method's final assignment (PREC: the final E-step's argmax), only the
  // clusters it used counted; 0 when fewer than 2 were used (metric undefined).
  double sh = 0, ch = 0;
  int non_empty = 0;  // clusters the seed-style assignment used
  bool defined = true;
  double seconds = 0;
  // SH after each empty cluster took the method's worst-explained users (all K used);
  // kUnknown for a run written before it was recorded that left clusters empty.
  double sh_all_k = kUnknown;
  // Attainable SH on this run's users: best found with all K used / with 2..K used.
  double bound_all_k = kUnknown, bound_at_most_k = kUnknown;
  // em.empty_clusters of a leaky-EM run ("keep" or "reassign"; "unrecorded" in a run JSON
  // written before it was recorded); "" for methods without the rule.
  std::string empty_clusters;
  // The experiment's heldout_share (0 in a run JSON written before it was recorded), and the
  // held-out label accuracy of the deployed (all-K) partition; kUnknown when the share is 0.
  double heldout_share = 0;
  double heldout_accuracy = kUnknown;
};

std::vector<RunScore> runClusteringExperiment(const ClusteringExperimentConfig& spec);

// 100 sh_all_k / bound_all_k; kUnknown when either is unknown or the bound is not positive.
double percentOfAllKBound(const RunScore& r);

// The two assignments a run is scored on.
struct ScoredAssignments {
  std::vector<int> seed_style;  // scored by sh, ch (the run JSON's users[].cluster)
  std::vector<int> all_k;       // scored by sh_all_k (users[].cluster_all_k)
  std::string empty_clusters;   // em.empty_clusters for a leaky-EM method, else ""
};

// From a method's returned z and its diagnosticsJson(). A method that reports its final
// E-step's N x K log-likelihoods (PREC: diagnostics.final_log_lik) is scored seed-style on
// their argmax, as the seed scores it; its all-K assignment fills each empty cluster with the
// user of lowest per-label log L_i,z_i from a cluster of two or more (the em.empty_clusters:
// reassign rule, learning::reassignEmptyClusters), and z must be the one of the two that
// `rule` deploys (prec::Error otherwise). Any other method is scored on z as returned. The
// baselines never leave a cluster empty (k-means refills an emptied cluster with the point
// farthest from its centre, Random deals K equal groups); one that did has no per-user fit to
// fill it from, which is a prec::Error.
ScoredAssignments scoredAssignments(const std::string& method, const std::vector<int>& z,
                                    const std::string& diagnostics_json,
                                    const learning::LabelledSegments& data, int k,
                                    learning::EmptyClusters rule);

// Markdown tables: Table 1 (mean over envs, dists and seeds) and the per-env table. The best
// mean per column and every method whose paired two-sided Wilcoxon p >= 0.05 against it are
// bold; pairs are the (env, dist, seed) runs (per env: the (dist, seed) runs). Per K the
// columns are SH, CH, all-K SH (bold by the same rule), all-K SH as a percentage of the
// all-K bound (mean over runs), the clusters used and, when the runs held labels out, the
// held-out accuracy (bold by the same rule); then the mean bounds per K, and a line
// naming PREC's empty-cluster rule. Table 1 ends with the mean number of non-empty clusters.
std::string table1Markdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks);
std::string perEnvMarkdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks);

}  // namespace prec::eval
