#include "eval/wilcoxon.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/error.h"

namespace prec::eval {
namespace {

// P(W+ <= t) under H0 for n untied ranks 1..n: count subsets of {1..n} by their sum.
double exactCdf(int n, double t) {
  const int max_sum = n * (n + 1) / 2;
  std::vector<double> count(max_sum + 1, 0.0);
  count[0] = 1.0;
  for (int r = 1; r <= n; ++r)
    for (int s = max_sum; s >= r; --s) count[s] += count[s - r];
  const int upto = static_cast<int>(std::floor(t + 1e-9));
  double below = 0.0;
  for (int s = 0; s <= std::min(upto, max_sum); ++s) below += count[s];
  return below / std::ldexp(1.0, n);
}

}  // namespace

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size())
    throw Error(msg("wilcoxon: paired samples differ in length, ", x.size(), " vs ", y.size()));
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = x[i] - y[i];
    if (!std::isfinite(v)) throw Error(msg("wilcoxon: pair ", i, " difference is ", v));
    if (v != 0.0) d.push_back(v);
  }
  WilcoxonResult out;
  const int n = static_cast<int>(d.size());
  out.n_used = n;
  if (n == 0) return out;

  // Average ranks of |d|; tie groups feed the variance correction.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  std::vector<double> rank(n);
  double tie_term = 0.0;
  bool ties = false;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const double avg = 0.5 * (i + j) + 1.0;
    for (int k = i; k <= j; ++k) rank[order[k]] = avg;
    const double t = j - i + 1;
    if (t > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    i = j + 1;
  }
  double w_plus = 0.0, w_minus = 0.0;
  for (int i = 0; i < n; ++i) (d[i] > 0 ? w_plus : w_minus) += rank[i];
  out.statistic = std::min(w_plus, w_minus);

  if (n <= kWilcoxonExactMaxN && !ties) {
    out.exact = true;
    out.p_value = std::min(1.0, 2.0 * exactCdf(n, out.statistic));
  } else {
    const double mean = n * (n + 1) / 4.0;
    const double var = n * (n + 1) * (2.0 * n + 1) / 24.0 - tie_term / 48.0;
    const double z = var > 0 ? (out.statistic - mean) / std::sqrt(var) : 0.0;
    out.p_value = std::min(1.0, std::erfc(std::fabs(z) / std::sqrt(2.0)));
  }
  return out;
}

}  // namespace prec::eval
