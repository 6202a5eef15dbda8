// Markdown tables of the clustering experiment (Table 1 and the per-env table).
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "eval/clustering_experiment.h"
#include "eval/wilcoxon.h"

namespace prec::eval {
namespace {

constexpr double kAlpha = 0.05;

using Key = std::tuple<std::string, std::string, std::uint64_t>;  // env, dist, seed

// method -> (pair key -> value) for one K and metric, restricted to `env` ("" = all).
std::map<std::string, std::map<Key, double>> collect(const std::vector<RunScore>& runs, int k,
                                                     bool sh, const std::string& env) {
  std::map<std::string, std::map<Key, double>> out;
  for (const RunScore& r : runs)
    if (r.k == k && (env.empty() || r.env == env))
      out[r.method][{r.env, r.dist, r.seed}] = sh ? r.sh : r.ch;
  return out;
}

double mean(const std::map<Key, double>& v) {
  double s = 0;
  for (const auto& [key, x] : v) s += x;
  return v.empty() ? std::nan("") : s / v.size();
}

// Bold set of one column: the best mean, and every method the paired Wilcoxon cannot tell
// from it.
std::map<std::string, bool> boldColumn(const std::map<std::string, std::map<Key, double>>& col) {
  std::string best;
  for (const auto& [m, v] : col)
    if (best.empty() || mean(v) > mean(col.at(best))) best = m;
  std::map<std::string, bool> bold;
  for (const auto& [m, v] : col) {
    if (m == best) {
      bold[m] = true;
      continue;
    }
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

std::string table(const std::vector<RunScore>& runs, const std::vector<std::string>& methods,
                  const std::vector<int>& ks, const std::string& env, bool with_env_column) {
  std::ostringstream o;
  o << (with_env_column ? "| Env " : "") << "| Method |";
  for (int k : ks) o << " K=" << k << " SH | K=" << k << " CH |";
  o << "\n" << (with_env_column ? "|---" : "") << "|---|";
  for (std::size_t i = 0; i < ks.size(); ++i) o << "---:|---:|";
  o << "\n";
  std::map<int, std::map<std::string, std::map<Key, double>>> sh, ch;
  std::map<int, std::map<std::string, bool>> bold_sh, bold_ch;
  for (int k : ks) {
    sh[k] = collect(runs, k, true, env);
    ch[k] = collect(runs, k, false, env);
    bold_sh[k] = boldColumn(sh[k]);
    bold_ch[k] = boldColumn(ch[k]);
  }
  char buf[64];
  for (const std::string& m : methods) {
    if (with_env_column) o << "| " << env << " ";
    o << "| " << m << " |";
    for (int k : ks) {
      for (int metric = 0; metric < 2; ++metric) {
        auto& col = metric == 0 ? sh[k] : ch[k];
        auto& bold = metric == 0 ? bold_sh[k] : bold_ch[k];
        if (!col.count(m)) {
          o << " – |";
          continue;
        }
        std::snprintf(buf, sizeof buf, metric == 0 ? "%.3f" : "%.1f", mean(col[m]));
        o << " " << (bold[m] ? "**" : "") << buf << (bold[m] ? "**" : "") << " |";
      }
    }
    o << "\n";
  }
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
