// The clustering tables: means, the Wilcoxon bold rule, non-empty counts.
#include <gtest/gtest.h>

#include "eval/clustering_experiment.h"

namespace prec::eval {
namespace {

std::vector<RunScore> runs(double a_shift, double b_shift) {
  std::vector<RunScore> out;
  for (int s = 0; s < 8; ++s) {
    const double base = 0.1 * s;  // paired: the same run key for both methods
    out.push_back({"hopper", "d", "A", std::uint64_t(s), 2, base + a_shift, 10, 2, true, 0});
    out.push_back(
        {"hopper", "d", "B", std::uint64_t(s), 2, base + b_shift + 0.001 * s, 5, 1, false, 0});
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

}  // namespace
}  // namespace prec::eval
