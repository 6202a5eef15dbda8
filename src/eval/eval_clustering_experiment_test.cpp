// The clustering experiment's scoring: which assignment each SH scores (seed-style and
// all-K) and reading back run files written before the all-K SH and the bounds existed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/clustering_experiment.h"
#include "eval/clustering_metrics.h"
#include "util/error.h"

namespace prec::eval {
namespace {

using learning::EmptyClusters;

// Four users with 10, 10, 10 and 2 counted labels; everyone's argmax is cluster 0.
learning::LabelledSegments fourUsers() {
  learning::LabelledSegments d;
  d.num_users = 4;
  const int labels[4] = {10, 10, 10, 2};
  for (int u = 0; u < 4; ++u)
    for (int m = 0; m < labels[u]; ++m) {
      d.user.push_back(u);
      d.segment.push_back(0);
      d.value.push_back(1.0f);
      d.weight.push_back(1.0f);
    }
  // A skipped label (weight 0) does not count towards the per-label fit.
  d.user.push_back(3);
  d.segment.push_back(0);
  d.value.push_back(1.0f);
  d.weight.push_back(0.0f);
  return d;
}

std::string diagnostics() {
  // log L_ik; per label under cluster 0: -0.1, -0.2, -3, -4.
  return R"({"elbo_log": [], "final_log_lik": [[-1, -9, -9], [-2, -9, -9], [-30, -31, -39],
            [-8, -9, -9]]})";
}

TEST(ClusteringScoring, LeakyEmRunIsScoredOnArgmaxAndFilledForAllK) {
  const learning::LabelledSegments d = fourUsers();
  // keep: the method returns the argmax, which leaves clusters 1 and 2 empty.
  const ScoredAssignments keep =
      scoredAssignments("PREC", {0, 0, 0, 0}, diagnostics(), d, 3, EmptyClusters::kKeep);
  EXPECT_EQ(keep.seed_style, (std::vector<int>{0, 0, 0, 0}));
  // Worst per label first: user 3 (-4) takes cluster 1, then user 2 (-3) cluster 2.
  EXPECT_EQ(keep.all_k, (std::vector<int>{0, 0, 2, 1}));
  EXPECT_EQ(keep.empty_clusters, "keep");
  // reassign: the method deploys the filled assignment; seed-style SH still scores the argmax.
  const ScoredAssignments re =
      scoredAssignments("PREC", {0, 0, 2, 1}, diagnostics(), d, 3, EmptyClusters::kReassign);
  EXPECT_EQ(re.seed_style, keep.seed_style);
  EXPECT_EQ(re.all_k, keep.all_k);
  EXPECT_EQ(re.empty_clusters, "reassign");
  // An assignment that does not follow the rule it claims is an error.
  EXPECT_THROW(
      scoredAssignments("PREC", {0, 0, 0, 0}, diagnostics(), d, 3, EmptyClusters::kReassign),
      Error);
  EXPECT_THROW(scoredAssignments("PREC", {0, 0, 2, 1}, diagnostics(), d, 3, EmptyClusters::kKeep),
               Error);
}

TEST(ClusteringScoring, BaselinesAreScoredAsReturned) {
  const learning::LabelledSegments d = fourUsers();
  const ScoredAssignments a =
      scoredAssignments("K-Means", {2, 0, 1, 1}, "null", d, 3, EmptyClusters::kReassign);
  EXPECT_EQ(a.seed_style, (std::vector<int>{2, 0, 1, 1}));
  EXPECT_EQ(a.all_k, a.seed_style);
  EXPECT_EQ(a.empty_clusters, "");
  try {
    scoredAssignments("K-Means", {0, 0, 1, 1}, "null", d, 3, EmptyClusters::kReassign);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("K-Means: left 1 of 3 clusters empty"), std::string::npos)
        << e.what();
  }
}

// The best SH over every labelling that uses exactly k clusters.
double exhaustiveBest(const Eigen::MatrixXd& points, int k) {
  const int n = static_cast<int>(points.rows());
  std::vector<int> labels(n, 0);
  double best = -2.0;
  while (true) {
    if (countClusters(labels) == k) best = std::max(best, silhouetteScore(points, labels));
    int i = 0;
    while (i < n && ++labels[i] == k) labels[i++] = 0;
    if (i == n) return best;
  }
}

TEST(ClusteringScoring, ReadsBackRunsWrittenBeforeAllKAndBounds) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / "prec_eval_clustering_readback_test";
  fs::remove_all(out);
  const fs::path dir = out / "runs" / "hopper" / "three_groups" / "seed0";
  fs::create_directories(dir);
  Eigen::MatrixXd w(7, 3);
  w << 0.8, 0.1, 0.1, 0.7, 0.2, 0.1, 0.75, 0.15, 0.1, 0.1, 0.8, 0.1, 0.2, 0.7, 0.1, 0.1, 0.1, 0.8,
      0.2, 0.2, 0.6;
  auto write = [&](const std::string& file, const std::string& method, std::vector<int> z,
                   const nlohmann::json& diag) {
    nlohmann::json users = nlohmann::json::array();
    for (int i = 0; i < 7; ++i)
      users.push_back({{"w", {w(i, 0), w(i, 1), w(i, 2)}}, {"cluster", z[i]}});
    const nlohmann::json j = {
        {"env", "hopper"}, {"dist", "three_groups"}, {"seed", 0},
        {"k", 3},          {"method", method},       {"sh", silhouetteScore(w, z)},
        {"ch", 1.0},       {"defined", true},        {"non_empty", countClusters(z)},
        {"seconds", 1.0},  {"users", users},         {"diagnostics", diag}};
    std::ofstream(dir / file) << j.dump();
  };
  write("k-means_k3.json", "K-Means", {0, 0, 0, 1, 1, 2, 2}, nullptr);
  write("prec_k3.json", "PREC", {0, 0, 0, 1, 1, 1, 1}, {{"elbo_log", nlohmann::json::array()}});

  const std::string root = PREC_TEST_ROOT;
  ClusteringExperimentConfig spec;
  spec.envs = {"hopper"};
  spec.dists = {"three_groups"};
  spec.ks = {3};
  spec.seeds = {0};
  spec.methods = {"K-Means", "PREC"};
  spec.config = Config::load(root + "/config/paper.yaml");
  spec.descriptors = Config::load(root + "/config/descriptors.yaml");
  spec.users = Config::load(root + "/config/users.yaml");
  spec.pool_pattern = "/nonexistent/{env}.h5";  // nothing is re-run, so no pool is read
  spec.out_dir = out.string();
  spec.progress = false;
  const std::vector<RunScore> runs = runClusteringExperiment(spec);
  ASSERT_EQ(runs.size(), 2u);
  const RunScore& km = runs[0];
  const RunScore& prec = runs[1];
  // All K used: the all-K SH is the SH. Clusters left empty: unknown, not guessed.
  EXPECT_EQ(km.sh_all_k, km.sh);
  EXPECT_TRUE(std::isnan(prec.sh_all_k));
  EXPECT_EQ(km.empty_clusters, "");
  EXPECT_EQ(prec.empty_clusters, "unrecorded");
  // The bounds come from the stored w: the same for both methods, the exact optimum on
  // 7 points, and never below either method's SH.
  EXPECT_NEAR(km.bound_all_k, exhaustiveBest(w, 3), 1e-12);
  EXPECT_EQ(prec.bound_all_k, km.bound_all_k);
  EXPECT_NEAR(km.bound_at_most_k, std::max(exhaustiveBest(w, 2), exhaustiveBest(w, 3)), 1e-12);
  EXPECT_GE(km.bound_all_k, km.sh);
  EXPECT_GE(prec.bound_at_most_k, prec.sh);
  // Finished runs only: the two stored runs read back; a third method's missing run is an
  // error naming it, not a run started on the nonexistent pool.
  spec.finished_runs_only = true;
  EXPECT_EQ(runClusteringExperiment(spec).size(), 2u);
  spec.methods = {"K-Means", "MLP", "PREC"};
  try {
    runClusteringExperiment(spec);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1 of 3 runs are not finished"), std::string::npos) << what;
    EXPECT_NE(what.find("seed0/mlp_k3.json"), std::string::npos) << what;
  }
  spec.methods = {"K-Means", "PREC"};
  spec.finished_runs_only = false;
  // Those runs held nothing out: an experiment that holds labels out must not read them back.
  EXPECT_EQ(km.heldout_share, 0.0);
  EXPECT_TRUE(std::isnan(km.heldout_accuracy));
  spec.heldout_share = 0.2;
  try {
    runClusteringExperiment(spec);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("made with heldout_share 0, this experiment holds out 0.2"),
        std::string::npos)
        << e.what();
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace prec::eval
