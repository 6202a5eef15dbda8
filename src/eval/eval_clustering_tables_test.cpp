// The clustering tables: means, the Wilcoxon bold rule, non-empty counts, the all-K columns,
// the bounds and the empty-cluster rule line.
#include <gtest/gtest.h>

#include "eval/clustering_experiment.h"

namespace prec::eval {
namespace {

RunScore score(const std::string& method, int seed, int k, double sh, double ch, int non_empty,
               bool defined) {
  RunScore r;
  r.env = "hopper";
  r.dist = "d";
  r.method = method;
  r.seed = static_cast<std::uint64_t>(seed);
  r.k = k;
  r.sh = sh;
  r.ch = ch;
  r.non_empty = non_empty;
  r.defined = defined;
  return r;
}

std::vector<RunScore> runs(double a_shift, double b_shift) {
  std::vector<RunScore> out;
  for (int s = 0; s < 8; ++s) {
    const double base = 0.1 * s;  // paired: the same run key for both methods
    out.push_back(score("A", s, 2, base + a_shift, 10, 2, true));
    out.push_back(score("B", s, 2, base + b_shift + 0.001 * s, 5, 1, false));
  }
  return out;
}

TEST(ClusteringTables, BestAndIndistinguishableAreBold) {
  // A beats B on all 8 pairs: exact two-sided p = 2/256 < 0.05, so only A is bold in SH.
  std::string t = table1Markdown(runs(0.5, 0.0), {"A", "B"}, {2});
  EXPECT_NE(t.find("| A | **0.850** | **10.0** |"), std::string::npos) << t;
  EXPECT_NE(t.find("| B | 0.354 | 5.0 |"), std::string::npos) << t;
  // Non-empty clusters, and B's runs flagged as undefined.
  EXPECT_NE(t.find("| B | 1.00 (8 undefined) |"), std::string::npos) << t;
  // With differences of alternating sign, B ties A (p >= 0.05) and is bold too.
  std::vector<RunScore> mixed = runs(0.0, 0.0);
  for (auto& r : mixed)
    if (r.method == "B") r.sh += (r.seed % 2 ? 0.01 : -0.01);
  t = table1Markdown(mixed, {"A", "B"}, {2});
  EXPECT_NE(t.find("| A | **"), std::string::npos) << t;
  EXPECT_NE(t.find("| B | **"), std::string::npos) << t;
  EXPECT_NE(perEnvMarkdown(mixed, {"A", "B"}, {2}).find("### hopper"), std::string::npos);
}

TEST(ClusteringTables, AllKColumnsBoundsAndRule) {
  // A: all K used, all-K SH = SH. P: a leaky-EM method whose seed-style SH is high because it
  // left a cluster empty; its all-K SH is lower. Bounds 0.8 (all K) and 0.9 (at most K).
  std::vector<RunScore> rs;
  for (int s = 0; s < 8; ++s) {
    RunScore a = score("A", s, 3, 0.4, 50, 3, true);
    a.sh_all_k = 0.4;
    RunScore p = score("P", s, 3, 0.85, 90, 2, true);
    p.sh_all_k = 0.2;
    p.empty_clusters = "reassign";
    for (RunScore* r : {&a, &p}) {
      r->bound_all_k = 0.8;
      r->bound_at_most_k = 0.9;
    }
    rs.push_back(a);
    rs.push_back(p);
  }
  const std::string t = table1Markdown(rs, {"A", "P"}, {3});
  EXPECT_NE(t.find("| Method | K=3 SH | K=3 CH | K=3 SH all-K | K=3 % of bound | K=3 used |"),
            std::string::npos)
      << t;
  // P leads seed-style SH and CH, A leads the all-K SH (each bold alone: 8 of 8 pairs).
  EXPECT_NE(t.find("| A | 0.400 | 50.0 | **0.400** | 50% | 3.00 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| P | **0.850** | **90.0** | 0.200 | 25% | 2.00 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| all K used | 0.800 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| at most K used | 0.900 |"), std::string::npos) << t;
  EXPECT_NE(t.find("em.empty_clusters: reassign (8 runs)."), std::string::npos) << t;
  // The per-env table carries the same columns, bounds and rule line.
  const std::string e = perEnvMarkdown(rs, {"A", "P"}, {3});
  EXPECT_NE(e.find("| P | **0.850** | **90.0** | 0.200 | 25% | 2.00 |"), std::string::npos) << e;
  EXPECT_NE(e.find("| all K used | 0.800 |"), std::string::npos) << e;
  EXPECT_NE(e.find("reassign (8 runs)"), std::string::npos) << e;

  // One unknown all-K SH (an old run that left a cluster empty) makes the mean unknown rather
  // than a mean over the runs that used every cluster.
  rs[1].sh_all_k = RunScore::kUnknown;
  rs[1].empty_clusters = "unrecorded";
  const std::string u = table1Markdown(rs, {"A", "P"}, {3});
  EXPECT_NE(u.find("| P | **0.850** | **90.0** | – | – | 2.00 |"), std::string::npos) << u;
  EXPECT_NE(u.find("reassign (7 runs), unrecorded (1 run)."), std::string::npos) << u;
}

TEST(ClusteringTables, HeldOutAccuracyColumnOnlyWhenRunsHeldLabelsOut) {
  std::vector<RunScore> rs = runs(0.5, 0.0);
  EXPECT_EQ(table1Markdown(rs, {"A", "B"}, {2}).find("held-out acc"), std::string::npos);
  // B's partitions predict held-out labels better on all 8 pairs: B alone is bold there.
  for (RunScore& r : rs) r.heldout_accuracy = (r.method == "A" ? 0.70 : 0.80) + 0.01 * r.seed;
  const std::string t = table1Markdown(rs, {"A", "B"}, {2});
  EXPECT_NE(t.find("| K=2 used | K=2 held-out acc |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 2.00 | 0.735 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 1.00 | **0.835** |"), std::string::npos) << t;
}

TEST(ClusteringTables, PercentOfBound) {
  RunScore r;
  r.sh_all_k = 0.3;
  r.bound_all_k = 0.6;
  EXPECT_DOUBLE_EQ(percentOfAllKBound(r), 50.0);
  r.bound_all_k = RunScore::kUnknown;
  EXPECT_TRUE(std::isnan(percentOfAllKBound(r)));
  r.bound_all_k = 0.0;
  EXPECT_TRUE(std::isnan(percentOfAllKBound(r)));
}

}  // namespace
}  // namespace prec::eval
