#pragma once
// What a suite's directory holds, read without running anything: how many jobs finished,
// failed or are part-way, the welfare tables of the finished ones (best method and its
// Wilcoxon ties in bold), the ablation table and report.json, which scripts/plot_welfare.py
// draws as Figure 2 and the label-budget curves.
//
// Results are found across builds: a job's id hashes the code version, so after a rebuild the
// planned ids name empty directories. A planned job without a result of its own takes the
// result of a finished job on disk with the same parameters and the same non-code inputs
// (run config, pool content, descriptors, users); the report names the code versions its
// tables were made with. `prec suite run` still goes by the strict id.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suite/plan.h"

namespace prec::suite {

// Significance level of the two-sided paired Wilcoxon signed-rank test that decides which
// methods tie with the best (the paper's tables use 0.05).
constexpr double kTieAlpha = 0.05;

// "42.0 s", "3.5 min", "12.1 h".
std::string formatDuration(double seconds);

// One planned job and what the suite's directory holds for it.
struct JobOutcome {
  WelfareJob job;
  std::string id;     // the id under the current build
  std::string state;  // "finished", "part-way", "failed" or "not started"
  std::optional<JobResult> result;
  std::string code_version;  // of the build that made `result`
  std::string result_dir;    // the job directory `result` came from
  std::string error;         // error.txt of the job's own directory
  std::string elsewhere;     // unfinished, a directory of another build's same job: "part-way
                             // under code version <v> (job <id>)"
  double estimated_seconds = 0;
};

// The inputs of a job without the code version (and the pool's location): what a result made
// by another build must match to stand for the job.
std::string buildIndependentKey(const nlohmann::json& job_inputs);

// Per planned job (plan order): its own result when it finished under the current build, else
// the newest finished result on disk (<out>/jobs/*/job.json) with the same build-independent
// key, else its state (and, in `elsewhere`, another build's unfinished directory of it).
std::vector<JobOutcome> jobOutcomes(const SuitePlan& plan);

std::vector<JobResult> finishedResults(const std::vector<JobOutcome>& outcomes);
std::vector<JobResult> finishedResults(const SuitePlan& plan);  // of jobOutcomes(plan)

// Per method: jobs finished, started (a directory without a result), failed (error.txt) and
// not started; the estimated CPU time left; the code versions the finished results came from.
std::string statusText(const std::vector<JobOutcome>& outcomes, const std::string& current_code);
// Of jobOutcomes(plan), against the running build's code version.
std::string statusText(const SuitePlan& plan);

// The welfare metrics, in table order.
enum class Metric { kUtilitarian, kEgalitarian, kNash };
const std::vector<Metric>& allMetrics();
std::string metricName(Metric m);  // "utilitarian", "egalitarian", "nash"
double metricValue(const JobResult& r, Metric m);

// The paired samples a metric's tie test compares, keyed so that equal keys pair up across
// methods; `prefix` names the run (its seed, and K in the ablation table):
//   utilitarian  u_i per user, key prefix/user id (the welfare is their mean);
//   Nash         log u_i per user (its log is their mean), u_i floored at 1e-12 so that a
//                user who gets nothing ranks as the largest loss;
//   egalitarian  the r-th lowest u_i for the worst-off ranks r = 0 .. worst_off - 1, key
//                prefix/#r (the welfare is their mean; the users at a rank may differ).
std::map<std::string, double> pairedSamples(const JobResult& r, Metric m,
                                            const std::string& prefix);

// One method's entry in a tie test: its cell mean and its paired samples.
struct TieCandidate {
  double mean = 0;
  std::map<std::string, double> samples;
};
// The methods in bold: the highest mean, and every method whose samples paired with the
// best's (the keys both have) a two-sided Wilcoxon signed-rank test at `alpha` does not tell
// from them. A method sharing no key with the best is not bold.
std::map<std::string, bool> boldMethods(const std::map<std::string, TieCandidate>& candidates,
                                        double alpha = kTieAlpha);

// Table 2's rows: full PREC and its ablations, each averaged over K = 2, 3, 5, or over the
// K that every variant with a finished run has (a mean over another K set would add the
// effect of K to the variant's).
struct AblationVariant {
  std::string label;   // "PREC", "w/o leaky EM", ...
  std::string method;  // method name without K: "PREC", "PREC-noLeaky", ...
};
const std::vector<AblationVariant>& ablationVariants();
const std::vector<int>& ablationKs();
// Whether the suite's methods hold any of the ablation variants (then the table is written).
bool hasAblations(const std::vector<std::string>& methods);

// One row of the ablation table in one (env, dist, noise, budget, steps) group.
struct AblationRow {
  AblationVariant variant;
  std::vector<int> finished_ks;    // K with at least one finished run, of ablationKs()
  std::vector<int> ks;             // the K its value averages: those every variant finished
  std::map<Metric, double> value;  // per metric: the mean over ks of each K's mean over seeds
  std::map<Metric, bool> bold;
};
std::vector<AblationRow> ablationRows(const std::vector<JobOutcome>& group);

// Markdown: one table per (env, dist, noise, label budget, IQL steps), methods x
// {utilitarian, egalitarian, Nash}, each cell the mean and standard deviation over the seeds
// that finished ("n/N seeds"), best and ties in bold, the code versions of its results; the
// ablation tables when the suite holds ablation methods; then the jobs whose cells are missing.
std::string welfareReportMarkdown(const std::vector<JobOutcome>& outcomes,
                                  const std::vector<std::string>& methods,
                                  const std::string& current_code, const std::string& command);
// Of jobOutcomes(plan) and the plan's methods, against the running build's code version.
std::string welfareReportMarkdown(const SuitePlan& plan, const std::string& command);

// report.json: {"current_code_version", "alpha", "metrics", "methods", "command",
// "cells": [{env, dist, noise, labels_per_user, iql_steps, metric, method, mean, std,
// n_seeds, n_jobs, code_versions, bold}], "ablation": [{env, dist, noise, labels_per_user,
// iql_steps, variant, method, ks, metric, mean, bold}]}. mean is null for a cell with no
// finished seed, std for one with fewer than two.
nlohmann::json welfareReportJson(const std::vector<JobOutcome>& outcomes,
                                 const std::vector<std::string>& methods,
                                 const std::string& current_code, const std::string& command);

}  // namespace prec::suite
