// The learner node's parameters (config/learner.yaml through learnerConfigFrom) and the
// goal -> TrainRequest rules: defaults for empty fields, run directories, resume detection.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "pipeline/learner_config.h"
#include "util/error.h"
#include "util/error_test_support.h"

namespace prec::pipeline {
namespace {

namespace fs = std::filesystem;

const std::string kLearnerYaml = std::string(PREC_TEST_ROOT) + "/config/learner.yaml";

LearnerConfig defaults() {
  LearnerConfig c;
  c.runs_dir = (fs::temp_directory_path() / "prec_learner_config_test").string();
  c.config = "/cfg/quick.yaml";
  c.config_yaml = "{iql: {steps: 10}}";
  c.pool = "/pools/hopper.h5";
  c.labels_db = "/labels/store.db";
  c.feedback_rate = 5;
  c.diagnostics_period = 1;
  return c;
}

TEST(LearnerConfig, ReadsTheCommittedFile) {
  const LearnerConfig c = learnerConfigFrom(Config::load(kLearnerYaml).root());
  EXPECT_FALSE(c.runs_dir.empty());
  EXPECT_GT(c.feedback_rate, 0);
  EXPECT_GT(c.diagnostics_period, 0);
}

TEST(LearnerConfig, NamesAMissingUnknownOrBadKey) {
  const std::string missing = errorOf([] {
    learnerConfigFrom(Config::parse("{runs_dir: r, config: '', config_yaml: '', pool: '', "
                                    "labels_db: '', diagnostics_period: 1}",
                                    "params")
                          .root());
  });
  EXPECT_NE(missing.find("feedback_rate: missing"), std::string::npos) << missing;
  const std::string unknown = errorOf([] {
    learnerConfigFrom(Config::parse("{runs_dir: r, config: '', config_yaml: '', pool: '', "
                                    "labels_db: '', feedback_rate: 5, diagnostics_period: 1, "
                                    "feedbak_rate: 2}",
                                    "params")
                          .root());
  });
  EXPECT_NE(unknown.find("feedbak_rate"), std::string::npos) << unknown;
  const std::string bad = errorOf([] {
    learnerConfigFrom(Config::parse("{runs_dir: r, config: '', config_yaml: '', pool: '', "
                                    "labels_db: '', feedback_rate: 0, diagnostics_period: 1}",
                                    "params")
                          .root());
  });
  EXPECT_NE(bad.find("feedback_rate"), std::string::npos) << bad;
}

TEST(LearnRequest, EmptyGoalFieldsTakeTheNodeDefaults) {
  LearnGoal g;
  g.k = 3;
  g.env = "hopper";
  const TrainRequest r = learnRequest(defaults(), g, "learn-1");
  EXPECT_EQ(r.run_id, "learn-1");
  EXPECT_EQ(r.run_dir, (fs::path(defaults().runs_dir) / "learn-1").string());
  EXPECT_EQ(r.k, 3);
  EXPECT_EQ(r.env, "hopper");
  EXPECT_EQ(r.config_path, "/cfg/quick.yaml");
  EXPECT_EQ(r.config_yaml, "{iql: {steps: 10}}");
  EXPECT_EQ(r.pool_path, "/pools/hopper.h5");
  EXPECT_EQ(r.labels_db, "/labels/store.db");
  EXPECT_TRUE(r.labels_path.empty());
  EXPECT_FALSE(r.resume);
}

TEST(LearnRequest, GoalFieldsWin) {
  LearnGoal g;
  g.k = 2;
  g.env = "walker2d";
  g.run_id = "mine";
  g.config_path = "/other.yaml";
  g.config_yaml = "{spr: {epochs: 1}}";
  g.pool_path = "/other.h5";
  g.labels_db = "/other.db";
  const TrainRequest r = learnRequest(defaults(), g, "unused");
  EXPECT_EQ(r.run_id, "mine");
  EXPECT_EQ(r.config_path, "/other.yaml");
  EXPECT_EQ(r.config_yaml, "{spr: {epochs: 1}}");
  EXPECT_EQ(r.pool_path, "/other.h5");
  EXPECT_EQ(r.labels_db, "/other.db");
}

TEST(LearnRequest, AnExistingRunResumes) {
  const LearnerConfig c = defaults();
  const fs::path dir = fs::path(c.runs_dir) / "existing";
  fs::remove_all(dir);
  LearnGoal g;
  g.run_id = "existing";
  EXPECT_FALSE(learnRequest(c, g, "").resume);
  fs::create_directories(dir);
  EXPECT_FALSE(learnRequest(c, g, "").resume);  // an empty directory holds no run
  std::ofstream(dir / "request.json") << "{}";
  EXPECT_TRUE(learnRequest(c, g, "").resume);
  fs::remove_all(dir);
}

TEST(LearnRequest, RefusesARunIdThatIsNotAPlainName) {
  for (const std::string id : {"../escape", "a/b", ".hidden", "sp ace"}) {
    LearnGoal g;
    g.run_id = id;
    const std::string e = errorOf([&] { learnRequest(defaults(), g, "x"); });
    EXPECT_NE(e.find("run_id: '" + id + "'"), std::string::npos) << id << ": " << e;
  }
}

}  // namespace
}  // namespace prec::pipeline
