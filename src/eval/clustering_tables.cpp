// Markdown tables of the clustering experiment (Table 1 and the per-env table).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <sstream>

#include "eval/clustering_experiment.h"
#include "eval/wilcoxon.h"

namespace prec::eval {
namespace {

constexpr double kAlpha = 0.05;

using Key = std::tuple<std::string, std::string, std::uint64_t>;  // env, dist, seed

// The per-K columns of the tables, in order; the held-out accuracy only when a run has one.
enum class Column { kSh, kCh, kShAllK, kPercentOfBound, kUsed, kHeldOut };

std::vector<Column> columnsOf(const std::vector<RunScore>& runs) {
  std::vector<Column> c = {Column::kSh, Column::kCh, Column::kShAllK, Column::kPercentOfBound,
                           Column::kUsed};
  for (const RunScore& r : runs)
    if (!std::isnan(r.heldout_accuracy)) {
      c.push_back(Column::kHeldOut);
      break;
    }
  return c;
}

const char* header(Column c) {
  switch (c) {
    case Column::kSh:
      return "SH";
    case Column::kCh:
      return "CH";
    case Column::kShAllK:
      return "SH all-K";
    case Column::kPercentOfBound:
      return "% of bound";
    case Column::kUsed:
      return "used";
    case Column::kHeldOut:
      return "held-out acc";
  }
  return "";
}
const char* format(Column c) {
  switch (c) {
    case Column::kCh:
      return "%.1f";
    case Column::kPercentOfBound:
      return "%.0f%%";
    case Column::kUsed:
      return "%.2f";
    default:
      return "%.3f";
  }
}
bool boldable(Column c) {
  return c == Column::kSh || c == Column::kCh || c == Column::kShAllK || c == Column::kHeldOut;
}

double value(const RunScore& r, Column c) {
  switch (c) {
    case Column::kSh:
      return r.sh;
    case Column::kCh:
      return r.ch;
    case Column::kShAllK:
      return r.sh_all_k;
    case Column::kPercentOfBound:
      return percentOfAllKBound(r);
    case Column::kUsed:
      return r.non_empty;
    case Column::kHeldOut:
      return r.heldout_accuracy;
  }
  return RunScore::kUnknown;
}

// method -> (pair key -> value) for one K and column, restricted to `env` ("" = all).
std::map<std::string, std::map<Key, double>> collect(const std::vector<RunScore>& runs, int k,
                                                     Column column, const std::string& env) {
  std::map<std::string, std::map<Key, double>> out;
  for (const RunScore& r : runs)
    if (r.k == k && (env.empty() || r.env == env))
      out[r.method][{r.env, r.dist, r.seed}] = value(r, column);
  return out;
}

// NaN when any value is unknown: a mean over the known runs only would be biased (the
// unknown all-K SH are those of runs that left clusters empty).
double mean(const std::map<Key, double>& v) {
  double s = 0;
  for (const auto& [key, x] : v) s += x;
  return v.empty() ? std::nan("") : s / v.size();
}

// Bold set of one column: the best mean, and every method the paired Wilcoxon cannot tell
// from it. Methods with an unknown mean are never bold.
std::map<std::string, bool> boldColumn(const std::map<std::string, std::map<Key, double>>& col) {
  std::string best;
  for (const auto& [m, v] : col)
    if (!std::isnan(mean(v)) && (best.empty() || mean(v) > mean(col.at(best)))) best = m;
  std::map<std::string, bool> bold;
  for (const auto& [m, v] : col) {
    if (m == best) {
      bold[m] = true;
      continue;
    }
    if (best.empty() || std::isnan(mean(v))) continue;
    std::vector<double> a, b;
    for (const auto& [key, x] : v) {
      auto it = col.at(best).find(key);
      if (it == col.at(best).end()) continue;
      a.push_back(x);
      b.push_back(it->second);
    }
    bold[m] = !a.empty() && wilcoxonSignedRank(a, b).p_value >= kAlpha;
  }
  return bold;
}

std::string formatted(const char* fmt, double x) {
  if (std::isnan(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// Mean attainable SH per K over the (env, dist, seed) cells of `runs` in `env`.
std::string boundTable(const std::vector<RunScore>& runs, const std::vector<int>& ks,
                       const std::string& env) {
  std::ostringstream o;
  o << "\nAttainable SH on the same users (best found over partitions of their true w; mean "
       "over the (env, dist, seed) cells):\n\n| Bound |";
  for (int k : ks) o << " K=" << k << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < ks.size(); ++i) o << "---:|";
  o << "\n";
  for (bool all_k : {true, false}) {
    o << (all_k ? "| all K used |" : "| at most K used |");
    for (int k : ks) {
      std::map<Key, double> cells;
      for (const RunScore& r : runs)
        if (r.k == k && (env.empty() || r.env == env))
          cells[{r.env, r.dist, r.seed}] = all_k ? r.bound_all_k : r.bound_at_most_k;
      o << " " << formatted("%.3f", mean(cells)) << " |";
    }
    o << "\n";
  }
  return o.str();
}

// Which empty-cluster rule the leaky-EM runs in `env` used, with run counts.
std::string ruleLine(const std::vector<RunScore>& runs, const std::string& env) {
  std::map<std::string, int> count;
  for (const RunScore& r : runs)
    if (!r.empty_clusters.empty() && (env.empty() || r.env == env)) ++count[r.empty_clusters];
  if (count.empty()) return "";
  std::ostringstream o;
  o << "\nEmpty-cluster rule of the leaky-EM (PREC) runs, em.empty_clusters:";
  const char* sep = " ";
  for (const auto& [rule, n] : count) {
    o << sep << rule << " (" << n << (n == 1 ? " run)" : " runs)");
    sep = ", ";
  }
  o << ".\n";
  return o.str();
}

std::string table(const std::vector<RunScore>& runs, const std::vector<std::string>& methods,
                  const std::vector<int>& ks, const std::string& env, bool with_env_column) {
  const std::vector<Column> columns = columnsOf(runs);
  std::ostringstream o;
  o << (with_env_column ? "| Env " : "") << "| Method |";
  for (int k : ks)
    for (Column c : columns) o << " K=" << k << " " << header(c) << " |";
  o << "\n" << (with_env_column ? "|---" : "") << "|---|";
  for (std::size_t i = 0; i < ks.size(); ++i)
    for (std::size_t c = 0; c < columns.size(); ++c) o << "---:|";
  o << "\n";
  std::map<std::pair<int, Column>, std::map<std::string, std::map<Key, double>>> cols;
  std::map<std::pair<int, Column>, std::map<std::string, bool>> bold;
  for (int k : ks)
    for (Column c : columns) {
      cols[{k, c}] = collect(runs, k, c, env);
      if (boldable(c)) bold[{k, c}] = boldColumn(cols[{k, c}]);
    }
  for (const std::string& m : methods) {
    if (with_env_column) o << "| " << env << " ";
    o << "| " << m << " |";
    for (int k : ks)
      for (Column c : columns) {
        auto& col = cols[{k, c}];
        if (!col.count(m)) {
          o << " – |";
          continue;
        }
        const bool b = boldable(c) && bold[{k, c}][m];
        o << " " << (b ? "**" : "") << formatted(format(c), mean(col[m])) << (b ? "**" : "")
          << " |";
      }
    o << "\n";
  }
  o << boundTable(runs, ks, env) << ruleLine(runs, env);
  return o.str();
}

}  // namespace

std::string table1Markdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks) {
  std::ostringstream o;
  o << table(runs, methods, ks, "", false);
  o << "\nNon-empty clusters (mean over runs; SH/CH count only the clusters used):\n\n| Method |";
  for (int k : ks) o << " K=" << k << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < ks.size(); ++i) o << "---:|";
  o << "\n";
  char buf[32];
  for (const std::string& m : methods) {
    o << "| " << m << " |";
    for (int k : ks) {
      double s = 0;
      int n = 0, undefined = 0;
      for (const RunScore& r : runs)
        if (r.method == m && r.k == k) {
          s += r.non_empty;
          ++n;
          undefined += !r.defined;
        }
      std::snprintf(buf, sizeof buf, "%.2f", n ? s / n : std::nan(""));
      o << " " << buf << (undefined ? " (" + std::to_string(undefined) + " undefined)" : "")
        << " |";
    }
    o << "\n";
  }
  return o.str();
}

std::string perEnvMarkdown(const std::vector<RunScore>& runs,
                           const std::vector<std::string>& methods, const std::vector<int>& ks) {
  std::vector<std::string> envs;
  for (const RunScore& r : runs)
    if (std::find(envs.begin(), envs.end(), r.env) == envs.end()) envs.push_back(r.env);
  std::ostringstream o;
  for (const std::string& env : envs)
    o << "\n### " << env << "\n\n" << table(runs, methods, ks, env, false);
  return o.str();
}

}  // namespace prec::eval
