// The suite report on synthetic results (no training): the bold/tie rule against a
// hand-computed Wilcoxon case, each metric's paired samples, the ablation table's averaging
// over K and its missing rows, the lookup of results made by another build, report.json's
// shape, and scripts/plot_welfare.py drawing PNGs from a report.json.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pipeline/run_dir.h"
#include "suite/report.h"
#include "util/error.h"

namespace prec::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kRoot = PREC_TEST_ROOT;

// A finished result of `method` on hopper/three_groups at (seed, noise, labels): one user per
// utility ("u0", "u1", ...), welfare from the utilities (egalitarian over `worst_off`, Nash the
// geometric mean).
JobResult result(const std::string& method, std::uint64_t seed, const std::vector<double>& u,
                 int noise = 0, int labels = 50, int worst_off = 2) {
  JobResult r;
  r.job = {method, "hopper", "three_groups", seed, noise, labels, 100};
  r.id = "id-" + method + "-" + std::to_string(seed);
  r.utilities = u;
  double sum = 0, log_sum = 0;
  std::vector<double> sorted = u;
  std::sort(sorted.begin(), sorted.end());
  double worst = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    r.user_ids.push_back("u" + std::to_string(i));
    sum += u[i];
    log_sum += std::log(u[i]);
    if (int(i) < worst_off) worst += sorted[i];
  }
  r.utilitarian = sum / double(u.size());
  r.nash = std::exp(log_sum / double(u.size()));
  r.egalitarian = worst / worst_off;
  r.worst_off = worst_off;
  return r;
}

JobOutcome finished(const JobResult& r, const std::string& code = "v1") {
  JobOutcome o;
  o.job = r.job;
  o.id = r.id;
  o.state = "finished";
  o.result = r;
  o.code_version = code;
  return o;
}

JobOutcome notStarted(const WelfareJob& job) {
  JobOutcome o;
  o.job = job;
  o.id = "id-" + job.method + "-" + std::to_string(job.seed);
  o.state = "not started";
  return o;
}

std::vector<double> minus(const std::vector<double>& a, const std::vector<double>& d) {
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(a[i] - d[i]);
  return out;
}

const std::vector<double> kBest = {0.70, 0.72, 0.74, 0.76, 0.78, 0.80};

// Against the best: B is lower on every user (W- = 0, n = 6: exact p = 2/64 = 0.031 < 0.05,
// not tied); C is lower on five users and higher on the one with the fifth-largest gap
// (W = 5, P(W <= 5) = 10/64: p = 20/64 = 0.3125, tied).
const std::vector<double> kDeltaB = {0.01, 0.02, 0.03, 0.04, 0.05, 0.06};
const std::vector<double> kDeltaC = {0.01, 0.02, 0.03, 0.04, -0.05, 0.06};

TEST(SuiteReport, TheBestAndItsWilcoxonTiesAreBold) {
  std::map<std::string, TieCandidate> c;
  for (const auto& [name, u] : std::map<std::string, std::vector<double>>{
           {"A", kBest}, {"B", minus(kBest, kDeltaB)}, {"C", minus(kBest, kDeltaC)}}) {
    const JobResult r = result(name, 0, u);
    c[name] = {r.utilitarian, pairedSamples(r, Metric::kUtilitarian, "seed0")};
  }
  const std::map<std::string, bool> bold = boldMethods(c);
  EXPECT_TRUE(bold.at("A"));
  EXPECT_FALSE(bold.at("B"));  // p = 0.031
  EXPECT_TRUE(bold.at("C"));   // p = 0.3125
  // At alpha 0.02 B ties too (0.031 >= 0.02); at 0.5 C no longer does.
  EXPECT_TRUE(boldMethods(c, 0.02).at("B"));
  EXPECT_FALSE(boldMethods(c, 0.5).at("C"));
  // A method that shares no pair with the best is never bold, nor one without a mean.
  c["D"] = {0.1, {{"seed9/u0", 0.1}}};
  c["E"] = {std::nan(""), {}};
  const std::map<std::string, bool> b2 = boldMethods(c);
  EXPECT_FALSE(b2.at("D"));
  EXPECT_FALSE(b2.at("E"));
}

TEST(SuiteReport, EachMetricPairsWhatItAverages) {
  const JobResult r = result("A", 3, {0.5, 0.2, 0.0, 0.9}, 0, 50, 2);
  const auto util = pairedSamples(r, Metric::kUtilitarian, "seed3");
  ASSERT_EQ(util.size(), 4u);
  EXPECT_DOUBLE_EQ(util.at("seed3/u1"), 0.2);
  const auto nash = pairedSamples(r, Metric::kNash, "seed3");
  EXPECT_DOUBLE_EQ(nash.at("seed3/u0"), std::log(0.5));
  EXPECT_DOUBLE_EQ(nash.at("seed3/u2"), std::log(1e-12));  // a user who gets nothing
  const auto egal = pairedSamples(r, Metric::kEgalitarian, "seed3");
  ASSERT_EQ(egal.size(), 2u);  // the worst-off ranks
  EXPECT_DOUBLE_EQ(egal.at("seed3/#0"), 0.0);
  EXPECT_DOUBLE_EQ(egal.at("seed3/#1"), 0.2);
}

TEST(SuiteReport, TheWelfareTableBoldsPerColumnAndNamesCodeVersions) {
  std::vector<JobOutcome> o = {finished(result("A", 0, kBest)),
                               finished(result("B", 0, minus(kBest, kDeltaB)), "v0"),
                               finished(result("C", 0, minus(kBest, kDeltaC))),
                               notStarted({"D", "hopper", "three_groups", 0, 0, 50, 100})};
  const std::string md = welfareReportMarkdown(o, {"A", "B", "C", "D"}, "v1", "");
  EXPECT_NE(md.find("| A | **0.750** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| B | 0.715 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| C | **0.732** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| D | – | – | – | 0/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("v0 (1 job), v1 (2 jobs, the current build)"), std::string::npos) << md;
  EXPECT_NE(md.find("1 of 4 jobs have not finished"), std::string::npos) << md;
  EXPECT_EQ(md.find("Ablations"), std::string::npos) << md;  // no ablation method
}

TEST(SuiteReport, TheAblationTableAveragesEveryRowOverTheSameKAndSaysWhatIsMissing) {
  std::vector<JobOutcome> o;
  // PREC at K = 2 (seeds 0, 1) and K = 3 (seed 0); K = 5 not run.
  o.push_back(finished(result("PREC(2)", 0, {0.6, 0.7, 0.8}, 0, 50, 1)));
  o.push_back(finished(result("PREC(2)", 1, {0.4, 0.5, 0.6}, 0, 50, 1)));
  o.push_back(finished(result("PREC(3)", 0, {0.2, 0.3, 0.4}, 0, 50, 1)));
  o.push_back(notStarted({"PREC(5)", "hopper", "three_groups", 0, 0, 50, 100}));
  // w/o SPR at K = 3 only; w/o leaky EM planned but not finished; w/o both not in the suite.
  o.push_back(finished(result("PREC-noSPR(3)", 0, {0.1, 0.22, 0.37}, 0, 50, 1)));
  o.push_back(notStarted({"PREC-noLeaky(2)", "hopper", "three_groups", 0, 0, 50, 100}));
  const std::vector<AblationRow> rows = ablationRows(o);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].variant.label, "PREC");
  EXPECT_EQ(rows[0].finished_ks, (std::vector<int>{2, 3}));
  // Only K = 3 is finished by both PREC and w/o SPR, so both rows average K = 3 alone: PREC's
  // K = 2 (0.6) would otherwise lift its row to 0.45 against w/o SPR's K = 3 only.
  EXPECT_EQ(rows[0].ks, (std::vector<int>{3}));
  EXPECT_NEAR(rows[0].value.at(Metric::kUtilitarian), 0.3, 1e-12);
  EXPECT_NEAR(rows[0].value.at(Metric::kEgalitarian), 0.2, 1e-12);  // the worst-off user
  EXPECT_EQ(rows[2].variant.label, "w/o SPR");
  EXPECT_EQ(rows[2].ks, (std::vector<int>{3}));
  EXPECT_NEAR(rows[2].value.at(Metric::kUtilitarian), 0.23, 1e-12);
  EXPECT_TRUE(rows[1].finished_ks.empty());
  EXPECT_TRUE(rows[1].ks.empty());
  EXPECT_TRUE(rows[1].value.empty());
  EXPECT_TRUE(rows[0].bold.at(Metric::kUtilitarian));
  // w/o SPR pairs with PREC on (K=3, seed 0): three pairs, all lower (by 0.1, 0.08, 0.03),
  // exact p = 2/8 = 0.25.
  EXPECT_TRUE(rows[2].bold.at(Metric::kUtilitarian));

  const std::vector<std::string> methods = {"PREC(2)", "PREC(3)", "PREC(5)", "PREC-noSPR(3)",
                                            "PREC-noLeaky(2)"};
  const std::string md = welfareReportMarkdown(o, methods, "v1", "");
  EXPECT_NE(md.find("| PREC | **0.300** | **0.200** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 3 (no finished PREC(5); K = 2 finished but left out: not every variant "
                    "has it) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| w/o leaky EM | – | – | – | missing: no finished run of PREC-noLeaky(2) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| w/o both | – | – | – | missing: no PREC-noBoth(K) in the suite |"),
            std::string::npos)
      << md;
}

TEST(SuiteReport, AblationVariantsThatShareNoKAreNotCompared) {
  std::vector<JobOutcome> o;
  o.push_back(finished(result("PREC(2)", 0, {0.6, 0.7, 0.8}, 0, 50, 1)));
  o.push_back(finished(result("PREC-noSPR(3)", 0, {0.1, 0.22, 0.37}, 0, 50, 1)));
  const std::vector<AblationRow> rows = ablationRows(o);
  EXPECT_EQ(rows[0].finished_ks, (std::vector<int>{2}));
  EXPECT_TRUE(rows[0].ks.empty());
  EXPECT_TRUE(rows[0].value.empty());
  EXPECT_TRUE(rows[2].value.empty());
  const std::string md = welfareReportMarkdown(o, {"PREC(2)", "PREC-noSPR(3)"}, "v1", "");
  EXPECT_NE(md.find("| PREC | – | – | – | not compared: no K that every variant finished (no "
                    "finished PREC(3, 5); K = 2 finished but left out: not every variant has "
                    "it) |"),
            std::string::npos)
      << md;
}

TEST(SuiteReport, ReportJsonHoldsEveryCellWithMissingOnesAsNull) {
  std::vector<JobOutcome> o = {finished(result("A", 0, kBest)),
                               finished(result("A", 1, minus(kBest, kDeltaC))),
                               finished(result("B", 0, minus(kBest, kDeltaB)), "v0"),
                               notStarted({"B", "hopper", "three_groups", 1, 0, 50, 100}),
                               notStarted({"C", "hopper", "three_groups", 0, 0, 50, 100})};
  const json j = welfareReportJson(o, {"A", "B", "C"}, "v1", "cmd");
  EXPECT_EQ(j.at("current_code_version"), "v1");
  EXPECT_EQ(j.at("metrics"), json({"utilitarian", "egalitarian", "nash"}));
  EXPECT_EQ(j.at("methods"), json({"A", "B", "C"}));
  EXPECT_DOUBLE_EQ(j.at("alpha").get<double>(), kTieAlpha);
  ASSERT_EQ(j.at("cells").size(), 9u);  // 3 methods x 3 metrics
  EXPECT_TRUE(j.at("ablation").empty());
  for (const json& c : j.at("cells")) {
    for (const char* k : {"env", "dist", "noise", "labels_per_user", "iql_steps", "metric",
                          "method", "mean", "std", "n_seeds", "n_jobs", "code_versions", "bold"})
      EXPECT_TRUE(c.contains(k)) << k << " in " << c.dump();
    if (c.at("method") == "A" && c.at("metric") == "utilitarian") {
      EXPECT_NEAR(c.at("mean").get<double>(), (0.75 + 0.75 - 0.11 / 6) / 2, 1e-12);
      EXPECT_GT(c.at("std").get<double>(), 0);
      EXPECT_EQ(c.at("n_seeds"), 2);
      EXPECT_EQ(c.at("code_versions"), json({"v1"}));
      EXPECT_TRUE(c.at("bold").get<bool>());
    }
    if (c.at("method") == "B") {
      EXPECT_TRUE(c.at("std").is_null());  // one seed
      EXPECT_EQ(c.at("n_jobs"), 2);
      EXPECT_EQ(c.at("code_versions"), json({"v0"}));
    }
    if (c.at("method") == "C") {
      EXPECT_TRUE(c.at("mean").is_null());
      EXPECT_EQ(c.at("n_seeds"), 0);
      EXPECT_FALSE(c.at("bold").get<bool>());
    }
  }
}

class SuiteReportDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("prec_suite_report_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static JobInputs inputs(const std::string& method, std::uint64_t seed, const std::string& code,
                          const std::string& config = "iql: {steps: 100}") {
    JobInputs in;
    in.job = {method, "hopper", "three_groups", seed, 0, 50, 100};
    in.pool_path = "/pools/hopper.h5";
    in.pool_sha256 = "abc";
    in.config_yaml = config;
    in.descriptors_yaml = "descriptors: {}";
    in.users_yaml = "users: {}";
    in.code_version = code;
    return in;
  }
  // A job directory as `run` leaves it: job.json, and result.json when finished (`json_result`
  // overrides what result.json holds).
  void writeJob(const JobInputs& in, const std::vector<double>& u, bool done = true,
                const json& json_result = nullptr) const {
    const fs::path dir = root_ / "jobs" / jobId(in);
    fs::create_directories(dir);
    pipeline::writeTextAtomically(dir / "job.json", jobInputsJson(in).dump(1));
    if (!done) return;
    JobResult r = result(in.job.method, in.job.seed, u);
    r.job = in.job;
    r.id = jobId(in);
    r.code_version = in.code_version;
    pipeline::writeTextAtomically(resultPath(dir.string()),
                                  (json_result.is_null() ? jobResultJson(r) : json_result).dump(1));
  }
  SuitePlan planOf(const std::vector<JobInputs>& jobs) const {
    SuitePlan p;
    p.out_dir = root_.string();
    for (const JobInputs& in : jobs) {
      PlannedJob j;
      j.inputs = in;
      j.id = jobId(in);
      j.paths = {(root_ / "jobs" / j.id).string(), (root_ / "cache").string()};
      p.config.methods.push_back(in.job.method);
      p.jobs.push_back(j);
    }
    return p;
  }
  fs::path root_;
};

TEST_F(SuiteReportDisk, ResultsOfAnotherBuildAreFoundByTheJobsParametersAndInputs) {
  // Made at v0: Pooled seed 0 (finished), Pooled seed 1 (part-way), Indiv seed 0 under another
  // config; at v1 (the current build) Indiv seed 1.
  writeJob(inputs("Pooled", 0, "v0"), {0.5, 0.6});
  writeJob(inputs("Pooled", 1, "v0"), {0.5, 0.6}, false);
  writeJob(inputs("Indiv", 0, "v0", "iql: {steps: 200}"), {0.1, 0.2});
  writeJob(inputs("Indiv", 1, "v1"), {0.3, 0.4});
  const SuitePlan plan = planOf({inputs("Pooled", 0, "v1"), inputs("Pooled", 1, "v1"),
                                 inputs("Indiv", 0, "v1"), inputs("Indiv", 1, "v1")});
  const std::vector<JobOutcome> o = jobOutcomes(plan);
  ASSERT_EQ(o.size(), 4u);
  ASSERT_TRUE(o[0].result.has_value());
  EXPECT_EQ(o[0].code_version, "v0");
  EXPECT_EQ(o[0].result_dir, (root_ / "jobs" / jobId(inputs("Pooled", 0, "v0"))).string());
  EXPECT_NE(o[0].id, jobId(inputs("Pooled", 0, "v0")));  // the strict id stays the current one
  EXPECT_DOUBLE_EQ(o[0].result->utilitarian, 0.55);
  EXPECT_FALSE(o[1].result.has_value());  // part-way at v0 is not a result
  EXPECT_EQ(o[1].state, "not started");   // and the v1 job has no directory
  EXPECT_NE(o[1].elsewhere.find("part-way under code version v0"), std::string::npos)
      << o[1].elsewhere;
  EXPECT_FALSE(o[2].result.has_value());  // another config is another job
  ASSERT_TRUE(o[3].result.has_value());
  EXPECT_EQ(o[3].code_version, "v1");

  const std::string status = statusText(o, "v1");
  EXPECT_NE(status.find("| Pooled | 2 | 1 | 0 | 0 | 1 |"), std::string::npos) << status;
  EXPECT_NE(status.find("finished with code version v0: 1 job (another build"), std::string::npos)
      << status;
  const std::string md = welfareReportMarkdown(o, plan.config.methods, "v1", "");
  EXPECT_NE(md.find("code versions v0 (1 job), v1 (1 job, the current build)."), std::string::npos)
      << md;
}

TEST_F(SuiteReportDisk, TheCurrentBuildsResultWinsAndAResultWithoutCodeVersionStillReads) {
  writeJob(inputs("Pooled", 0, "v0"), {0.1, 0.1});
  writeJob(inputs("Pooled", 0, "v1"), {0.9, 0.9});
  // A result.json written before the code version was kept: the version comes from job.json.
  JobResult old = result("Pooled", 1, {0.3, 0.3});
  old.job = inputs("Pooled", 1, "v0").job;
  json old_json = jobResultJson(old);
  old_json.erase("code_version");
  writeJob(inputs("Pooled", 1, "v0"), {}, true, old_json);
  const std::vector<JobOutcome> o =
      jobOutcomes(planOf({inputs("Pooled", 0, "v1"), inputs("Pooled", 1, "v1")}));
  ASSERT_TRUE(o[0].result && o[1].result);
  EXPECT_EQ(o[0].code_version, "v1");
  EXPECT_DOUBLE_EQ(o[0].result->utilitarian, 0.9);
  EXPECT_EQ(o[1].result->code_version, "");
  EXPECT_EQ(o[1].code_version, "v0");
}

// The plotting script draws Figure 2 and the label-budget curves from a report.json (skipped
// without /usr/bin/python3 and matplotlib).
TEST_F(SuiteReportDisk, PlotWelfareDrawsPngsFromReportJson) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  std::vector<JobOutcome> o;
  for (int labels : {10, 50})
    for (int noise : {0, 1})
      for (std::uint64_t seed : {0, 1}) {
        o.push_back(finished(result("Pooled", seed, {0.5, 0.6 + 0.1 * seed}, noise, labels)));
        o.push_back(finished(result("PREC(3)", seed, {0.6, 0.7}, noise, labels)));
      }
  o.push_back(notStarted({"Indiv", "hopper", "three_groups", 0, 0, 10, 100}));
  const fs::path report = root_ / "r.json";
  std::ofstream(report) << welfareReportJson(o, {"Pooled", "PREC(3)", "Indiv"}, "v1", "").dump(1);
  const std::string cmd = "/usr/bin/python3 " + (kRoot / "scripts/plot_welfare.py").string() + " " +
                          report.string() + " > " + (root_ / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << pipeline::readText(root_ / "log");
  for (const char* png : {"r_figure2.png", "r_budget_hopper.png"}) {
    const fs::path p = root_ / png;
    ASSERT_TRUE(fs::exists(p)) << p << ": " << pipeline::readText(root_ / "log");
    std::ifstream in(p, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  }
}

}  // namespace
}  // namespace prec::suite
