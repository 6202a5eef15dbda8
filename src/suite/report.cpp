#include "suite/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <tuple>

#include "data/pool.h"
#include "eval/wilcoxon.h"
#include "pipeline/run_dir.h"
#include "suite/executor.h"
#include "util/error.h"

namespace prec::suite {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Utilities below this count as this in the Nash samples' log (a user who gets nothing).
constexpr double kNashFloor = 1e-12;

// The cells of one table: its jobs differ only in method and seed.
using GroupKey = std::tuple<std::string, std::string, int, int, long>;  // env dist noise L steps

GroupKey groupOf(const WelfareJob& j) {
  return {j.env, j.dist, j.noise, j.labels_per_user, j.iql_steps};
}

// The outcomes of each group, groups in plan order.
std::vector<std::pair<GroupKey, std::vector<const JobOutcome*>>> groupsOf(
    const std::vector<JobOutcome>& outcomes) {
  std::vector<std::pair<GroupKey, std::vector<const JobOutcome*>>> groups;
  for (const JobOutcome& o : outcomes) {
    const GroupKey g = groupOf(o.job);
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const auto& e) { return e.first == g; });
    if (it == groups.end()) it = groups.insert(groups.end(), {g, {}});
    it->second.push_back(&o);
  }
  return groups;
}

std::string groupTitle(const GroupKey& g) {
  const auto& [env, dist, noise, labels, steps] = g;
  return msg(env, ", ", dist, ", noise ", noise, ", ", labels, " labels per user, ", steps,
             " IQL steps");
}

struct Stats {
  double mean = std::nan("");
  double std = std::nan("");  // sample standard deviation; NaN below two values
  std::size_t n = 0;
};

Stats statsOf(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / double(v.size() - 1));
  }
  return s;
}

std::string fixed3(double x) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << x;
  return o.str();
}

std::string cellText(const Stats& s, bool bold) {
  if (s.n == 0) return "–";
  std::string t = fixed3(s.mean);
  if (s.n > 1) t += " ± " + fixed3(s.std);
  return bold ? "**" + t + "**" : t;
}

json numberOrNull(double x) {
  return std::isnan(x) ? json(nullptr) : json(x);
}

// One method's cell in a group: its finished results' welfare per metric, the tie test's
// samples, how many of its jobs finished and with which code.
struct MethodCell {
  std::vector<const JobResult*> results;
  std::size_t jobs = 0;
  std::set<std::string> code_versions;
  Stats stats(Metric m) const {
    std::vector<double> v;
    for (const JobResult* r : results) v.push_back(metricValue(*r, m));
    return statsOf(v);
  }
  TieCandidate candidate(Metric m, const std::string& run_prefix) const {
    TieCandidate c{stats(m).mean, {}};
    for (const JobResult* r : results)
      for (const auto& kv : pairedSamples(*r, m, msg(run_prefix, "seed", r->job.seed)))
        c.samples.insert(kv);
    return c;
  }
};

std::map<std::string, MethodCell> cellsOf(const std::vector<const JobOutcome*>& group) {
  std::map<std::string, MethodCell> cells;
  for (const JobOutcome* o : group) {
    MethodCell& c = cells[o->job.method];
    ++c.jobs;
    if (o->result) {
      c.results.push_back(&*o->result);
      c.code_versions.insert(o->code_version);
    }
  }
  return cells;
}

// Per metric, the methods in bold among the group's methods with a finished result.
std::map<Metric, std::map<std::string, bool>> boldOfGroup(
    const std::map<std::string, MethodCell>& cells) {
  std::map<Metric, std::map<std::string, bool>> bold;
  for (Metric m : allMetrics()) {
    std::map<std::string, TieCandidate> candidates;
    for (const auto& [method, c] : cells)
      if (!c.results.empty()) candidates[method] = c.candidate(m, "");
    bold[m] = boldMethods(candidates);
  }
  return bold;
}

// "7f0d07d4c867 (8 jobs)", the current build marked.
std::string codeVersionsLine(const std::vector<const JobOutcome*>& group,
                             const std::string& current_code) {
  std::map<std::string, int> count;
  for (const JobOutcome* o : group)
    if (o->result) ++count[o->code_version.empty() ? "unknown" : o->code_version];
  if (count.empty()) return "No finished results.";
  std::ostringstream o;
  o << "Results made with code version" << (count.size() > 1 ? "s" : "") << " ";
  const char* sep = "";
  for (const auto& [code, n] : count) {
    o << sep << code << " (" << n << (n == 1 ? " job" : " jobs")
      << (code == current_code ? ", the current build" : "") << ")";
    sep = ", ";
  }
  if (!count.count(current_code)) o << "; the current build is " << current_code;
  o << ".";
  return o.str();
}

// "PREC-noSPR(3)" -> ("PREC-noSPR", 3); K = 0 for a name without an argument.
std::pair<std::string, int> splitMethod(const std::string& name) {
  const auto open = name.find('(');
  if (open == std::string::npos || name.back() != ')') return {name, 0};
  try {
    return {name.substr(0, open), std::stoi(name.substr(open + 1))};
  } catch (const std::exception&) {
    return {name, 0};
  }
}

std::string joined(const std::vector<int>& v) {
  std::ostringstream o;
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
  return o.str();
}

// The jobs of a group run by `variant` at `k`.
std::vector<const JobOutcome*> variantJobs(const std::vector<const JobOutcome*>& group,
                                           const std::string& variant, int k) {
  std::vector<const JobOutcome*> out;
  for (const JobOutcome* o : group)
    if (splitMethod(o->job.method) == std::make_pair(variant, k)) out.push_back(o);
  return out;
}

// Each variant's finished cell per K, in ablationVariants() order.
std::vector<std::map<int, MethodCell>> finishedAblationCells(
    const std::vector<const JobOutcome*>& ptrs) {
  std::vector<std::map<int, MethodCell>> out;
  for (const AblationVariant& v : ablationVariants()) {
    std::map<int, MethodCell> by_k;
    for (int k : ablationKs()) {
      std::map<std::string, MethodCell> cells = cellsOf(variantJobs(ptrs, v.method, k));
      if (!cells.empty() && !cells.begin()->second.results.empty())
        by_k.emplace(k, cells.begin()->second);
    }
    out.push_back(std::move(by_k));
  }
  return out;
}

// The K finished by every variant that finished any (none if two share no K).
std::vector<int> commonKs(const std::vector<std::map<int, MethodCell>>& finished) {
  std::vector<int> common;
  for (int k : ablationKs()) {
    bool everywhere = false;
    for (const auto& by_k : finished) {
      if (by_k.empty()) continue;
      everywhere = by_k.count(k) > 0;
      if (!everywhere) break;
    }
    if (everywhere) common.push_back(k);
  }
  return common;
}

std::vector<AblationRow> ablationRowsOf(const std::vector<const JobOutcome*>& ptrs) {
  const std::vector<std::map<int, MethodCell>> finished = finishedAblationCells(ptrs);
  const std::vector<int> common = commonKs(finished);
  std::vector<AblationRow> rows;
  std::map<Metric, std::map<std::string, TieCandidate>> candidates;
  for (std::size_t i = 0; i < ablationVariants().size(); ++i) {
    const AblationVariant& v = ablationVariants()[i];
    AblationRow row{v, {}, {}, {}, {}};
    for (const auto& kv : finished[i]) row.finished_ks.push_back(kv.first);
    if (!finished[i].empty()) row.ks = common;
    std::map<Metric, std::vector<double>> per_k;
    std::map<Metric, TieCandidate> cand;
    for (int k : row.ks) {
      const MethodCell& c = finished[i].at(k);
      for (Metric m : allMetrics()) {
        per_k[m].push_back(c.stats(m).mean);
        for (const auto& kv : c.candidate(m, msg("K", k, "/")).samples) cand[m].samples.insert(kv);
      }
    }
    if (!row.ks.empty())
      for (Metric m : allMetrics()) {
        row.value[m] = statsOf(per_k[m]).mean;
        cand[m].mean = row.value[m];
        candidates[m][v.label] = cand[m];
      }
    rows.push_back(std::move(row));
  }
  for (Metric m : allMetrics()) {
    const std::map<std::string, bool> bold = boldMethods(candidates[m]);
    for (AblationRow& row : rows)
      if (!row.ks.empty()) row.bold[m] = bold.at(row.variant.label);
  }
  return rows;
}

std::string ablationMarkdown(const GroupKey& g, const std::vector<const JobOutcome*>& group) {
  std::ostringstream o;
  o << "\n## Ablations: " << groupTitle(g) << "\n\n"
    << "| variant | utilitarian | egalitarian | Nash | K averaged over |\n"
    << "|---|---|---|---|---|\n";
  for (const AblationRow& row : ablationRowsOf(group)) {
    o << "| " << row.variant.label << " |";
    for (Metric m : allMetrics()) {
      const auto v = row.value.find(m);
      if (v == row.value.end()) {
        o << " – |";
        continue;
      }
      const bool b = row.bold.at(m);
      o << " " << (b ? "**" : "") << fixed3(v->second) << (b ? "**" : "") << " |";
    }
    std::vector<int> planned, absent, unshared;
    for (int k : ablationKs()) {
      const auto has = [k](const std::vector<int>& v) {
        return std::find(v.begin(), v.end(), k) != v.end();
      };
      if (!variantJobs(group, row.variant.method, k).empty()) planned.push_back(k);
      if (!has(row.finished_ks)) absent.push_back(k);
      if (has(row.finished_ks) && !has(row.ks)) unshared.push_back(k);
    }
    std::vector<std::string> notes;
    if (!absent.empty())
      notes.push_back("no finished " + row.variant.method + "(" + joined(absent) + ")");
    if (!unshared.empty())
      notes.push_back("K = " + joined(unshared) +
                      " finished but left out: not every variant has it");
    std::string note;
    for (const std::string& n : notes) note += (note.empty() ? " (" : "; ") + n;
    if (!note.empty()) note += ")";
    if (planned.empty())
      o << " missing: no " << row.variant.method << "(K) in the suite |\n";
    else if (row.finished_ks.empty())
      o << " missing: no finished run of " << row.variant.method << "(" << joined(planned)
        << ") |\n";
    else if (row.ks.empty())
      o << " not compared: no K that every variant finished" << note << " |\n";
    else
      o << " " << joined(row.ks) << note << " |\n";
  }
  return o.str();
}

// A job directory under <out>/jobs, of any build.
struct DiskJob {
  fs::path dir;
  bool finished = false;
  fs::file_time_type written;  // of result.json, or of the directory
  std::string code_version;    // from job.json
};

// Every job directory under <out>/jobs by build-independent key: finished ones first, each
// part newest first.
std::map<std::string, std::vector<DiskJob>> jobsOnDisk(const std::string& out_dir) {
  std::map<std::string, std::vector<DiskJob>> found;
  const fs::path jobs = fs::path(out_dir) / "jobs";
  if (!fs::is_directory(jobs)) return found;
  for (const fs::directory_entry& e : fs::directory_iterator(jobs)) {
    const fs::path inputs = e.path() / "job.json";
    if (!fs::exists(inputs)) continue;
    json j;
    try {
      j = json::parse(pipeline::readText(inputs));
    } catch (const json::exception& ex) {
      throw Error(msg(inputs.string(), ": not a job's inputs (", ex.what(), ")"));
    }
    const bool finished = jobFinished(e.path().string());
    found[buildIndependentKey(j)].push_back(
        {e.path(), finished,
         fs::last_write_time(finished ? fs::path(resultPath(e.path().string())) : e.path()),
         j.value("code_version", "")});
  }
  for (auto& [key, v] : found)
    std::sort(v.begin(), v.end(), [](const DiskJob& a, const DiskJob& b) {
      if (a.finished != b.finished) return a.finished;
      return a.written != b.written ? a.written > b.written : a.dir < b.dir;
    });
  return found;
}

}  // namespace

std::string formatDuration(double s) {
  std::ostringstream o;
  o.precision(1);
  o << std::fixed;
  if (s >= 3600)
    o << s / 3600 << " h";
  else if (s >= 60)
    o << s / 60 << " min";
  else
    o << s << " s";
  return o.str();
}

std::string buildIndependentKey(const json& job_inputs) {
  json k = job_inputs;
  k.erase("code_version");
  k.erase("pool_path");  // where the pool lies is not an input; its content is
  return k.dump();
}

std::vector<JobOutcome> jobOutcomes(const SuitePlan& plan) {
  const std::map<std::string, std::vector<DiskJob>> on_disk = jobsOnDisk(plan.out_dir);
  std::vector<JobOutcome> out;
  for (const PlannedJob& j : plan.jobs) {
    JobOutcome o;
    o.job = j.inputs.job;
    o.id = j.id;
    o.estimated_seconds = j.estimatedSeconds();
    o.error = jobError(j.paths.job_dir);
    std::string dir, code;
    const auto same = on_disk.find(buildIndependentKey(jobInputsJson(j.inputs)));
    if (jobFinished(j.paths.job_dir)) {
      dir = j.paths.job_dir;
      code = j.inputs.code_version;
    } else if (same != on_disk.end() && same->second.front().finished) {
      dir = same->second.front().dir.string();
      code = same->second.front().code_version;
    } else if (same != on_disk.end()) {
      for (const DiskJob& d : same->second)
        if (d.dir != fs::path(j.paths.job_dir)) {
          o.elsewhere =
              msg(!jobError(d.dir.string()).empty() ? "failed" : "part-way", " under code version ",
                  d.code_version, " (job ", d.dir.filename().string(), ")");
          break;
        }
    }
    if (!dir.empty()) {
      o.result = readJobResult(resultPath(dir));
      o.result_dir = dir;
      o.code_version = o.result->code_version.empty() ? code : o.result->code_version;
      o.state = "finished";
    } else {
      o.state = !o.error.empty()              ? "failed"
                : fs::exists(j.paths.job_dir) ? "part-way"
                                              : "not started";
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<JobResult> finishedResults(const std::vector<JobOutcome>& outcomes) {
  std::vector<JobResult> out;
  for (const JobOutcome& o : outcomes)
    if (o.result) out.push_back(*o.result);
  return out;
}

std::string statusText(const std::vector<JobOutcome>& outcomes, const std::string& current_code) {
  struct Counts {
    int total = 0, finished = 0, started = 0, failed = 0;
    double left = 0;
  };
  std::map<std::string, Counts> by_method;
  std::vector<std::string> method_order;
  std::map<std::string, int> by_code;
  Counts all;
  for (const JobOutcome& o : outcomes) {
    if (!by_method.count(o.job.method)) method_order.push_back(o.job.method);
    if (o.result) ++by_code[o.code_version.empty() ? "unknown" : o.code_version];
    for (Counts* k : {&by_method[o.job.method], &all}) {
      ++k->total;
      if (o.result) {
        ++k->finished;
        continue;
      }
      k->left += o.estimated_seconds;
      if (o.state == "failed")
        ++k->failed;
      else if (o.state == "part-way")
        ++k->started;
    }
  }
  std::ostringstream o;
  o << "| method | jobs | finished | part-way | failed | not started | est. CPU left |\n"
    << "|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const Counts& c) {
    o << "| " << name << " | " << c.total << " | " << c.finished << " | " << c.started << " | "
      << c.failed << " | " << c.total - c.finished - c.started - c.failed << " | "
      << formatDuration(c.left) << " |\n";
  };
  for (const std::string& m : method_order) row(m, by_method[m]);
  row("all", all);
  for (const auto& [code, n] : by_code)
    o << "finished with code version " << code << ": " << n << (n == 1 ? " job" : " jobs")
      << (code == current_code ? " (the current build)"
                               : " (another build; `run` redoes them under this one)")
      << "\n";
  for (const JobOutcome& j : outcomes)
    if (!j.error.empty() && !j.result)
      o << "failed: job " << j.id << " (" << describeJob(j.job) << "): " << j.error;
  return o.str();
}

const std::vector<Metric>& allMetrics() {
  static const std::vector<Metric> all = {Metric::kUtilitarian, Metric::kEgalitarian,
                                          Metric::kNash};
  return all;
}

std::string metricName(Metric m) {
  switch (m) {
    case Metric::kUtilitarian:
      return "utilitarian";
    case Metric::kEgalitarian:
      return "egalitarian";
    case Metric::kNash:
      return "nash";
  }
  return "";
}

double metricValue(const JobResult& r, Metric m) {
  switch (m) {
    case Metric::kUtilitarian:
      return r.utilitarian;
    case Metric::kEgalitarian:
      return r.egalitarian;
    case Metric::kNash:
      return r.nash;
  }
  return std::nan("");
}

std::map<std::string, double> pairedSamples(const JobResult& r, Metric m,
                                            const std::string& prefix) {
  if (r.user_ids.size() != r.utilities.size())
    throw Error(msg("result of job ", r.id, ": ", r.user_ids.size(), " user ids, ",
                    r.utilities.size(), " utilities"));
  std::map<std::string, double> out;
  if (m == Metric::kEgalitarian) {
    std::vector<double> sorted = r.utilities;
    std::sort(sorted.begin(), sorted.end());
    const int n = std::min<int>(r.worst_off, static_cast<int>(sorted.size()));
    for (int i = 0; i < n; ++i) out[msg(prefix, "/#", i)] = sorted[std::size_t(i)];
    return out;
  }
  for (std::size_t i = 0; i < r.utilities.size(); ++i) {
    const double u = r.utilities[i];
    out[prefix + "/" + r.user_ids[i]] = m == Metric::kNash ? std::log(std::max(u, kNashFloor)) : u;
  }
  return out;
}

std::map<std::string, bool> boldMethods(const std::map<std::string, TieCandidate>& candidates,
                                        double alpha) {
  std::string best;
  for (const auto& [method, c] : candidates)
    if (!std::isnan(c.mean) && (best.empty() || c.mean > candidates.at(best).mean)) best = method;
  std::map<std::string, bool> bold;
  for (const auto& [method, c] : candidates) {
    if (best.empty() || std::isnan(c.mean)) {
      bold[method] = false;
      continue;
    }
    if (method == best) {
      bold[method] = true;
      continue;
    }
    std::vector<double> mine, best_values;
    for (const auto& [key, x] : c.samples) {
      const auto it = candidates.at(best).samples.find(key);
      if (it == candidates.at(best).samples.end()) continue;
      mine.push_back(x);
      best_values.push_back(it->second);
    }
    bold[method] = !mine.empty() && eval::wilcoxonSignedRank(mine, best_values).p_value >= alpha;
  }
  return bold;
}

const std::vector<AblationVariant>& ablationVariants() {
  static const std::vector<AblationVariant> v = {{"PREC", "PREC"},
                                                 {"w/o leaky EM", "PREC-noLeaky"},
                                                 {"w/o SPR", "PREC-noSPR"},
                                                 {"w/o both", "PREC-noBoth"}};
  return v;
}

const std::vector<int>& ablationKs() {
  static const std::vector<int> ks = {2, 3, 5};
  return ks;
}

bool hasAblations(const std::vector<std::string>& methods) {
  for (const std::string& m : methods) {
    const std::string base = splitMethod(m).first;
    for (const AblationVariant& v : ablationVariants())
      if (v.method != "PREC" && base == v.method) return true;
  }
  return false;
}

std::vector<AblationRow> ablationRows(const std::vector<JobOutcome>& group) {
  std::vector<const JobOutcome*> ptrs;
  for (const JobOutcome& o : group) ptrs.push_back(&o);
  return ablationRowsOf(ptrs);
}

std::string welfareReportMarkdown(const std::vector<JobOutcome>& outcomes,
                                  const std::vector<std::string>& methods,
                                  const std::string& current_code, const std::string& command) {
  const auto groups = groupsOf(outcomes);
  std::ostringstream o;
  o << "# Welfare suite\n\n"
    << "Each cell: the mean ± standard deviation over the seeds that finished (utilities "
       "u_i = w_i . E[phi] of the policy serving user i; egalitarian = the mean of the "
       "worst-off share, Nash = the geometric mean). Bold: the best mean of the column and "
       "every method a two-sided paired Wilcoxon signed-rank test at alpha = "
    << kTieAlpha
    << " cannot tell from it; the pairs are the same seed's users (utilitarian: u_i, Nash: "
       "log u_i) or the same seed's worst-off ranks (egalitarian: the r-th lowest u_i).\n";
  for (const auto& [g, group] : groups) {
    const std::map<std::string, MethodCell> cells = cellsOf(group);
    const auto bold = boldOfGroup(cells);
    o << "\n## " << groupTitle(g) << "\n\n"
      << codeVersionsLine(group, current_code) << "\n\n"
      << "| method | utilitarian | egalitarian | Nash | seeds |\n|---|---|---|---|---|\n";
    for (const std::string& method : methods) {
      const auto it = cells.find(method);
      if (it == cells.end()) continue;
      o << "| " << method << " |";
      for (Metric m : allMetrics()) {
        const auto b = bold.at(m).find(method);
        o << " " << cellText(it->second.stats(m), b != bold.at(m).end() && b->second) << " |";
      }
      o << " " << it->second.results.size() << "/" << it->second.jobs << " |\n";
    }
  }
  if (hasAblations(methods)) {
    o << "\n# Ablations (Table 2)\n\nEach cell: the mean over K of each PREC(K) variant's "
         "mean over the seeds that finished, over the K that every variant with a finished run "
         "has, so that every row averages the same K. Bold as above, the pairs taken on the "
         "same K and seed.\n";
    for (const auto& [g, group] : groups) o << ablationMarkdown(g, group);
  }
  std::vector<const JobOutcome*> missing;
  for (const JobOutcome& j : outcomes)
    if (!j.result) missing.push_back(&j);
  o << "\n## Missing cells\n\n";
  if (missing.empty())
    o << "None: every job of the suite finished.\n";
  else {
    o << missing.size() << " of " << outcomes.size() << " jobs have not finished:\n\n";
    for (const JobOutcome* j : missing)
      o << "- " << describeJob(j->job) << " (job " << j->id << ", " << j->state
        << (j->elsewhere.empty() ? "" : "; " + j->elsewhere) << ")\n";
  }
  if (!command.empty()) o << "\nMade by `" << command << "`.\n";
  return o.str();
}

json welfareReportJson(const std::vector<JobOutcome>& outcomes,
                       const std::vector<std::string>& methods, const std::string& current_code,
                       const std::string& command) {
  json metrics = json::array();
  for (Metric m : allMetrics()) metrics.push_back(metricName(m));
  json out = {{"current_code_version", current_code},
              {"alpha", kTieAlpha},
              {"metrics", metrics},
              {"methods", methods},
              {"command", command},
              {"cells", json::array()},
              {"ablation", json::array()}};
  const auto groups = groupsOf(outcomes);
  for (const auto& [g, group] : groups) {
    const auto& [env, dist, noise, labels, steps] = g;
    const json where = {{"env", env},
                        {"dist", dist},
                        {"noise", noise},
                        {"labels_per_user", labels},
                        {"iql_steps", steps}};
    const std::map<std::string, MethodCell> cells = cellsOf(group);
    const auto bold = boldOfGroup(cells);
    for (const std::string& method : methods) {
      const auto it = cells.find(method);
      if (it == cells.end()) continue;
      for (Metric m : allMetrics()) {
        const Stats s = it->second.stats(m);
        const auto b = bold.at(m).find(method);
        json cell = where;
        cell["metric"] = metricName(m);
        cell["method"] = method;
        cell["mean"] = numberOrNull(s.mean);
        cell["std"] = numberOrNull(s.std);
        cell["n_seeds"] = s.n;
        cell["n_jobs"] = it->second.jobs;
        cell["code_versions"] = it->second.code_versions;
        cell["bold"] = b != bold.at(m).end() && b->second;
        out["cells"].push_back(cell);
      }
    }
    if (!hasAblations(methods)) continue;
    for (const AblationRow& row : ablationRowsOf(group))
      for (Metric m : allMetrics()) {
        json cell = where;
        cell["variant"] = row.variant.label;
        cell["method"] = row.variant.method;
        cell["ks"] = row.ks;
        cell["finished_ks"] = row.finished_ks;
        cell["metric"] = metricName(m);
        const auto v = row.value.find(m);
        cell["mean"] = v == row.value.end() ? json(nullptr) : json(v->second);
        cell["bold"] = v != row.value.end() && row.bold.at(m);
        out["ablation"].push_back(cell);
      }
  }
  return out;
}

std::vector<JobResult> finishedResults(const SuitePlan& plan) {
  return finishedResults(jobOutcomes(plan));
}

std::string statusText(const SuitePlan& plan) {
  return statusText(jobOutcomes(plan), data::codeVersion());
}

std::string welfareReportMarkdown(const SuitePlan& plan, const std::string& command) {
  return welfareReportMarkdown(jobOutcomes(plan), plan.config.methods, data::codeVersion(),
                               command);
}

}  // namespace prec::suite
