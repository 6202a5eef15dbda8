#pragma once
// Two-sided paired Wilcoxon signed-rank test, as scipy.stats.wilcoxon with its defaults
// (zero_method="wilcox": zero differences are dropped before ranking). The exact null
// distribution is used when at most kExactMaxN differences remain and none are tied;
// otherwise the normal approximation with the tie-corrected variance (no continuity
// correction, scipy's default).
#include <vector>

namespace prec::eval {

struct WilcoxonResult {
  double statistic = 0.0;  // min(W+, W-)
  double p_value = 1.0;    // 1.0 when every difference is zero (no evidence either way)
  int n_used = 0;          // pairs left after dropping zero differences
  bool exact = false;
};

constexpr int kWilcoxonExactMaxN = 50;

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace prec::eval
