// `prec suite plan|run|run-job|status|report SUITE.yaml`: the welfare suite (src/suite). Thin:
// flags, the progress bar and printing.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.h"
#include "data/pool.h"
#include "suite/executor.h"
#include "suite/plan.h"
#include "suite/report.h"
#include "suite/slurm_executor.h"
#include "util/error.h"
#include "util/progress.h"

namespace prec::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: prec suite plan SUITE.yaml [--out DIR]\n"
    "       prec suite run SUITE.yaml [--out DIR] [--workers N] [--quiet]\n"
    "       prec suite run SUITE.yaml --executor slurm [--out DIR] [--partition P]\n"
    "                      [--slurm-opts=\"OPTS\"] [--no-wait] [--quiet]\n"
    "       prec suite run-job SUITE.yaml [--out DIR] (--index N | --id ID) [--quiet]\n"
    "       prec suite status SUITE.yaml [--out DIR]\n"
    "       prec suite report SUITE.yaml [--out DIR] [--md FILE]\n"
    "  SUITE.yaml  a suite file (config/suites/): methods x envs x dists x seeds x noise x\n"
    "              label budgets x IQL steps, each one welfare job\n"
    "  --out       the suite's directory: jobs/<id>/ and the shared SPR cache (default\n"
    "              results/suites/<suite file name>)\n"
    "  plan    the job count and the estimated CPU time (from the suite's stage_costs: file)\n"
    "  run     runs the unfinished jobs, --workers at once (default the suite's workers:),\n"
    "          one BLAS thread each; Ctrl-C stops them at a checkpoint, run again to resume\n"
    "          --executor slurm: one SLURM job array over the unfinished jobs instead (sbatch,\n"
    "          one CPU per task), then waits for it with the same progress and summary;\n"
    "          --partition P (default the cluster's default partition), --slurm-opts more\n"
    "          sbatch options split at spaces, --no-wait submits and prints the array id;\n"
    "          Ctrl-C scancels the array (its tasks stop at a checkpoint)\n"
    "  run-job runs (or resumes) one job in this process, by its index in the plan or its\n"
    "          id, as an array task does; exit status 1 (and error.txt) when it fails\n"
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
  const Flags f(args, 2,
                {"out", "workers", "quiet", "md", "executor", "partition", "slurm-opts", "no-wait",
                 "index", "id"});
  if (f.positional().size() != 1 || (verb != "plan" && verb != "run" && verb != "run-job" &&
                                     verb != "status" && verb != "report")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string suite_path = f.positional()[0];
  const std::string out =
      f.get("out", (fs::path("results/suites") / fs::path(suite_path).stem()).string());
  const long long workers_flag = f.getInt("workers", 0);
  const bool quiet = f.has("quiet");
  const std::string md = f.get("md", (fs::path(out) / "report.md").string());
  // Flags of run and run-job only: asked for there, so another verb rejects them.
  std::string executor = "local";
  suite::SlurmConfig slurm;
  bool no_wait = false;
  if (verb == "run") {
    executor = f.get("executor", "local");
    if (executor != "local" && executor != "slurm")
      throw Error(msg("--executor ", executor, " is neither local nor slurm"));
    if (executor == "slurm") {
      if (workers_flag > 0) throw Error("--workers: the SLURM executor runs one task per job");
      slurm.suite_path = suite_path;
      slurm.prec_command = fs::read_symlink("/proc/self/exe").string();
      slurm.partition = f.get("partition", "");
      const std::string opts_text = f.get("slurm-opts", "");
      if (opts_text == "true")  // the flag without a value
        throw Error("--slurm-opts needs its options after '=': --slurm-opts=\"--time=2:00:00\"");
      std::istringstream opts(opts_text);
      for (std::string o; opts >> o;) slurm.sbatch_args.push_back(o);
      no_wait = f.has("no-wait");
    }
  }
  const bool by_index = verb == "run-job" && f.has("index");
  const long long job_index = by_index ? f.getInt("index", 0) : -1;
  const std::string job_id = verb == "run-job" ? f.get("id", "") : "";
  if (verb == "run-job" && by_index == !job_id.empty())
    throw Error("run-job: give exactly one of --index N and --id ID");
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
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  constexpr std::uint64_t kTicks = 10000;
  if (verb == "run-job") {
    const suite::PlannedJob& job =
        by_index ? suite::plannedJobAt(plan, job_index) : suite::plannedJobWithId(plan, job_id);
    ProgressBar bar(msg("job ", job.id), kTicks, !quiet);
    const suite::JobRunStatus r = suite::runJobAsTask(
        job,
        [&](const suite::JobProgress& p) {
          bar.setNote(p.stage);
          bar.set(static_cast<std::uint64_t>(kTicks * p.fraction));
        },
        &g_cancel);
    bar.finish();
    if (r.kind == suite::JobRunStatus::Kind::failed) {
      std::fprintf(stderr, "%s\n", suite::failedJobLine(job, r.error).c_str());
      return 1;
    }
    const bool done = r.kind == suite::JobRunStatus::Kind::finished;
    std::printf("job %s (%s): %s\n", job.id.c_str(), suite::describeJob(job.inputs.job).c_str(),
                done ? "finished" : "stopped at a checkpoint; run again to resume");
    return done ? 0 : 130;
  }
  // The SLURM executor submits first, so --no-wait and a refused submission show no bar.
  suite::SlurmSubmission sub;
  if (executor == "slurm") {
    sub = suite::submitSuiteToSlurm(plan, slurm);
    if (!sub.array_id.empty())
      std::printf("submitted SLURM array %s: %zu jobs (%s)\n", sub.array_id.c_str(),
                  sub.jobs.size(), sub.script_path.c_str());
    else
      std::printf("every job has finished: nothing submitted\n");
    std::fflush(stdout);
    if (no_wait) {
      if (!sub.array_id.empty())
        std::printf("prec suite status %s --out %s shows progress; scancel %s stops it\n",
                    suite_path.c_str(), out.c_str(), sub.array_id.c_str());
      return 0;
    }
  }
  ProgressBar bar(msg("suite ", fs::path(suite_path).stem().string()), kTicks, !quiet);
  auto show = [&](const suite::SuiteProgress& p) {
    bar.setNote(msg(p.finished, "/", p.total, " jobs",
                    p.failed ? msg(", ", p.failed, " failed") : "",
                    p.note.empty() ? "" : "  " + p.note));
    bar.set(p.total_seconds > 0
                ? static_cast<std::uint64_t>(kTicks * p.done_seconds / p.total_seconds)
                : kTicks);
  };
  const int workers = workers_flag > 0 ? static_cast<int>(workers_flag) : plan.config.workers;
  const suite::SuiteRunSummary s = executor == "local"
                                       ? suite::runSuiteLocally(plan, workers, show, &g_cancel)
                                       : suite::waitForSlurmArray(plan, sub, show, &g_cancel);
  bar.finish();
  std::printf("%d jobs: %d finished before, %d finished now, %d failed, %d stopped\n", total,
              s.skipped, s.finished, s.failed, s.cancelled);
  for (const std::string& e : s.errors) std::printf("  %s\n", e.c_str());
  if (s.cancelled > 0 || g_cancel.load())
    std::printf("stopped: run the same command again to resume\n");
  return s.failed > 0 ? 1 : (g_cancel.load() ? 130 : 0);
}

const bool kRegistered = registerCommand(
    {"suite", "the welfare suite: plan, run (local or SLURM executor), run-job, status, report",
     &runSuite, kUsage});

}  // namespace
}  // namespace prec::cli
