// `prec suite plan|run|status|report SUITE.yaml`: the welfare suite (src/suite). Thin: flags,
// the progress bar and printing.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "command.h"
#include "data/pool.h"
#include "suite/executor.h"
#include "suite/plan.h"
#include "suite/report.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: prec suite plan SUITE.yaml [--out DIR]\n"
    "       prec suite run SUITE.yaml [--out DIR] [--workers N] [--quiet]\n"
    "       prec suite status SUITE.yaml [--out DIR]\n"
    "       prec suite report SUITE.yaml [--out DIR] [--md FILE]\n"
    "  SUITE.yaml  a suite file (config/suites/): methods x envs x dists x seeds x noise x\n"
    "              label budgets x IQL steps, each one welfare job\n"
    "  --out       the suite's directory: jobs/<id>/ and the shared SPR cache (default\n"
    "              results/suites/<suite file name>)\n"
    "  plan    the job count and the estimated CPU time (from the suite's stage_costs: file)\n"
    "  run     runs the unfinished jobs, --workers at once (default the suite's workers:),\n"
    "          one BLAS thread each; Ctrl-C stops them at a checkpoint, run again to resume\n"
    "  status  what has finished, without running anything, and the per-stage costs measured\n"
    "          on the finished jobs (a stage_costs: section)\n"
    "  report  the welfare tables (methods x metrics, mean and spread over seeds, best and\n"
    "          Wilcoxon ties in bold), the ablation tables, the missing cells (default --md\n"
    "          DIR/report.md) and report.json beside it for scripts/plot_welfare.py; finds\n"
    "          results made by earlier builds of the same job\n";

std::atomic<bool> g_cancel{false};

extern "C" void onInterrupt(int) {
  g_cancel.store(true);
}

int runSuite(const std::vector<std::string>& args) {
  if (args.size() < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string verb = args[1];
  const Flags f(args, 2, {"out", "workers", "quiet", "md"});
  if (f.positional().size() != 1 ||
      (verb != "plan" && verb != "run" && verb != "status" && verb != "report")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string suite_path = f.positional()[0];
  const std::string out =
      f.get("out", (fs::path("results/suites") / fs::path(suite_path).stem()).string());
  const long long workers_flag = f.getInt("workers", 0);
  const bool quiet = f.has("quiet");
  const std::string md = f.get("md", (fs::path(out) / "report.md").string());
  f.rejectUnknown();
  const suite::SuitePlan plan = suite::planSuite(suite_path, out);
  const int total = static_cast<int>(plan.jobs.size());

  if (verb == "plan") {
    const double all = plan.estimatedSeconds(false), left = plan.estimatedSeconds(true);
    std::printf("%s: %d jobs (%d finished), estimated CPU time %s, %s left\n", suite_path.c_str(),
                total, plan.finishedCount(), suite::formatDuration(all).c_str(),
                suite::formatDuration(left).c_str());
    std::printf("  at %d jobs at once: about %s of wall time left\n", plan.config.workers,
                suite::formatDuration(left / plan.config.workers).c_str());
    std::printf("  costs from %s (measured on %s)\n", plan.config.stage_costs.c_str(),
                plan.costs.measured_on.c_str());
    std::map<std::string, double> by_stage;
    for (const suite::PlannedJob& j : plan.jobs)
      for (const auto& [stage, s] : j.estimate) by_stage[stage] += s;
    for (const auto& [stage, s] : by_stage)
      std::printf("  %-8s %s\n", stage.c_str(), suite::formatDuration(s).c_str());
    return 0;
  }
  if (verb == "status") {
    const std::vector<suite::JobOutcome> outcomes = suite::jobOutcomes(plan);
    const std::vector<suite::JobResult> done = suite::finishedResults(outcomes);
    std::printf("%s (%s): %zu of %d jobs finished\n\n%s\n", suite_path.c_str(), out.c_str(),
                done.size(), total, suite::statusText(outcomes, data::codeVersion()).c_str());
    if (!done.empty())
      std::printf("per-stage costs measured on the %zu finished jobs (CPU s, one BLAS thread):\n%s",
                  done.size(),
                  suite::measuredCostsYaml(done, msg("the finished jobs of ", suite_path)).c_str());
    return 0;
  }
  if (verb == "report") {
    // report.json sits beside the Markdown (FILE.md -> FILE.json), so --md elsewhere writes
    // nothing into the suite's directory.
    const std::string json_path = fs::path(md).replace_extension(".json").string();
    if (json_path == md) throw Error(msg("--md: ", md, " ends in .json, report.json's name"));
    const std::string command = "prec suite report " + suite_path + " --out " + out;
    const std::vector<suite::JobOutcome> outcomes = suite::jobOutcomes(plan);
    const std::string text =
        suite::welfareReportMarkdown(outcomes, plan.config.methods, data::codeVersion(), command);
    fs::create_directories(fs::path(md).parent_path().empty() ? fs::path(".")
                                                              : fs::path(md).parent_path());
    std::ofstream(md) << text;
    std::ofstream(json_path) << suite::welfareReportJson(outcomes, plan.config.methods,
                                                         data::codeVersion(), command)
                                    .dump(1)
                             << "\n";
    std::fputs(text.c_str(), stdout);
    std::printf("written to %s and %s\nfigures: /usr/bin/python3 scripts/plot_welfare.py %s\n",
                md.c_str(), json_path.c_str(), json_path.c_str());
    return 0;
  }
  const int workers = workers_flag > 0 ? static_cast<int>(workers_flag) : plan.config.workers;
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  constexpr std::uint64_t kTicks = 10000;
  ProgressBar bar(msg("suite ", fs::path(suite_path).stem().string()), kTicks, !quiet);
  const suite::SuiteRunSummary s = suite::runSuiteLocally(
      plan, workers,
      [&](const suite::SuiteProgress& p) {
        bar.setNote(msg(p.finished, "/", p.total, " jobs",
                        p.failed ? msg(", ", p.failed, " failed") : "",
                        p.note.empty() ? "" : "  " + p.note));
        bar.set(p.total_seconds > 0
                    ? static_cast<std::uint64_t>(kTicks * p.done_seconds / p.total_seconds)
                    : kTicks);
      },
      &g_cancel);
  bar.finish();
  std::printf("%d jobs: %d finished before, %d finished now, %d failed, %d stopped\n", total,
              s.skipped, s.finished, s.failed, s.cancelled);
  for (const std::string& e : s.errors) std::printf("  %s\n", e.c_str());
  if (s.cancelled > 0 || g_cancel.load())
    std::printf("stopped: run the same command again to resume\n");
  return s.failed > 0 ? 1 : (g_cancel.load() ? 130 : 0);
}

const bool kRegistered = registerCommand(
    {"suite", "the welfare suite: plan, run (local executor), status, report", &runSuite, kUsage});

}  // namespace
}  // namespace prec::cli
