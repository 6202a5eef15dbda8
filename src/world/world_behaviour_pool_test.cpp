#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "data/pool.h"
#include "robots/robot_info.h"
#include "util/error.h"
#include "world/pool_generate.h"

namespace prec::world {
namespace {

// A planner budget small enough for a unit test; the real one is config/pools.yaml.
std::string writeTinyConfig() {
  std::string path = msg(::testing::TempDir(), "/prec_pools_", getpid(), ".yaml");
  std::ofstream out(path);
  out << "hopper:\n"
         "  weights: {vel: 1, lateral: 0, height: 20, upright: 10, ctrl: 0.01, smooth: 0.02, "
         "fall_penalty: 50, max_tilt: 0}\n"
         "  target_height: 1.1\n";
  for (const char* tier : {"medium", "expert"}) {
    out << "  " << tier << ":\n"
        << "    planner: {horizon: 10, knots: 3, samples: 6, noise: 0.3, temperature: 0.1, "
           "substeps: 2, euler: 1}\n"
           "    speed: [0.5, 1.5]\n    lean: [-0.05, 0.05]\n    ctrl_scale: [0.5, 2]\n"
           "    smooth_scale: [0.5, 2]\n    action_noise: 0.05\n";
  }
  return path;
}

GenerateRequest tinyRequest(const std::string& config, std::uint64_t seed) {
  GenerateRequest o;
  o.env = "hopper";
  o.transitions = 150;
  o.mix = {1, 2, 2};
  o.seed = seed;
  o.threads = 2;
  o.segment_length = 20;
  o.config_path = config;
  return o;
}

TEST(PoolGenerate, SameSeedGivesIdenticalDatasets) {
  std::string config = writeTinyConfig();
  GenerateRequest with_infos = tinyRequest(config, 4);
  with_infos.infos = true;
  data::Pool a = generatePool(with_infos);
  GenerateRequest one_thread = with_infos;
  one_thread.threads = 1;
  data::Pool b = generatePool(one_thread);
  ASSERT_EQ(a.nq, 6);
  ASSERT_EQ(a.qpos.size(), a.size() * 6u);
  data::Pool c = generatePool(tinyRequest(config, 5));
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.next_observations, b.next_observations);
  EXPECT_EQ(a.terminals, b.terminals);
  EXPECT_EQ(a.qpos, b.qpos);
  EXPECT_EQ(a.segment_starts, b.segment_starts);
  EXPECT_NE(a.observations, c.observations) << "another seed should give another pool";
  std::remove(config.c_str());
}

TEST(PoolGenerate, SplitsTheBudgetByTierAndWritesAValidFile) {
  std::string config = writeTinyConfig();
  data::Pool p = generatePool(tinyRequest(config, 1));
  ASSERT_EQ(p.size(), 150u);
  std::size_t per_tier[3] = {0, 0, 0};
  for (const auto& e : p.episodes) per_tier[static_cast<int>(e.tier)] += e.length;
  EXPECT_EQ(per_tier[0], 30u);
  EXPECT_EQ(per_tier[1], 60u);
  EXPECT_EQ(per_tier[2], 60u);
  // infos/qpos and infos/qvel are left out unless GenerateRequest::infos asks for them.
  EXPECT_EQ(p.nq, 0);
  EXPECT_EQ(p.nv, 0);
  EXPECT_TRUE(p.qpos.empty() && p.qvel.empty());
  // Every episode ends on a terminal or a timeout, and the next observation of a step is
  // the observation of the following step inside an episode.
  for (const auto& e : p.episodes) {
    const auto last = e.start + e.length - 1;
    EXPECT_TRUE(p.terminals[last] || p.timeouts[last]) << "episode at " << e.start;
    for (auto i = e.start; i < last; ++i)
      ASSERT_EQ(p.next_observations[i * p.obs_dim], p.observations[(i + 1) * p.obs_dim]);
  }
  std::string path = msg(::testing::TempDir(), "/prec_pool_gen_", getpid(), ".h5");
  data::savePool(p, path);
  data::Pool q = data::loadPool(path);
  EXPECT_EQ(q.observations, p.observations);
  EXPECT_NE(q.generator.find("\"samples\":6"), std::string::npos) << q.generator;
  // No absolute path of this machine in the metadata: the config is named relative to its
  // project directory (here the parent of the temp folder).
  EXPECT_EQ(q.generator.find("\"config\":\"/"), std::string::npos) << q.generator;
  std::remove(path.c_str());
  std::remove(config.c_str());
}

TEST(PoolGenerate, ParsesMixAndConfigWithClearErrors) {
  EXPECT_EQ(parseMix("1:2:2"), (std::array<int, 3>{1, 2, 2}));
  EXPECT_EQ(parseMix("0:0:3"), (std::array<int, 3>{0, 0, 3}));
  for (const char* bad : {"1:2", "1:2:2:1", "a:b:c", "-1:2:2", "0:0:0", "1:2:2x"})
    EXPECT_THROW(parseMix(bad), Error) << bad;
  std::string config = writeTinyConfig();
  try {
    loadGeneratorConfig(config, "ant");
    ADD_FAILURE() << "missing env accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'ant'"), std::string::npos) << e.what();
  }
  std::remove(config.c_str());
  // The committed config has both tiers for every robot.
  const std::string repo = std::string(PREC_TEST_ROOT) + "/config/pools.yaml";
  for (const auto& env : robots::robotNames()) EXPECT_NO_THROW(loadGeneratorConfig(repo, env));
  // A key the loader does not read (a typo) is an error naming it and the file.
  const std::string typo = msg(::testing::TempDir(), "/prec_pools_typo_", getpid(), ".yaml");
  {
    std::ifstream in(writeTinyConfig());
    std::ofstream(typo) << in.rdbuf() << "  target_heigth: 1.0\n";
  }
  try {
    loadGeneratorConfig(typo, "hopper");
    ADD_FAILURE() << "typo accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hopper.target_heigth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(typo), std::string::npos) << e.what();
  }
  std::remove(typo.c_str());
}

TEST(PoolGenerate, ReadsOptionalWeightsAndThePriorPath) {
  // Each optional key lands in its own field (max_height was once filled from progress).
  std::string path = msg(::testing::TempDir(), "/prec_pools_opt_", getpid(), ".yaml");
  {
    std::ofstream out(path);
    out << "hopper:\n"
           "  weights: {vel: 1, lateral: 0, height: 0, upright: 0, ctrl: 0, smooth: 0, "
           "fall_penalty: 50, max_tilt: 0, max_height: 0.9, progress: 0.5}\n"
           "  target_height: 1.1\n";
    for (const char* tier : {"medium", "expert"})
      out << "  " << tier << ":\n"
          << (std::string(tier) == "expert" ? "    prior: data/priors/hopper.yaml\n" : "")
          << "    planner: {horizon: 10, knots: 3, samples: 6, noise: 0.3, temperature: 0.1, "
             "substeps: 2, euler: 1"
          << (std::string(tier) == "expert" ? ", residual_decay: 0.5" : "") << "}\n"
             "    speed: [0.5, 1.5]\n    lean: [0, 0]\n    ctrl_scale: [1, 1]\n"
             "    smooth_scale: [1, 1]\n    action_noise: 0\n";
  }
  GeneratorConfig cfg = loadGeneratorConfig(path, "hopper");
  EXPECT_DOUBLE_EQ(cfg.expert.weights.max_height, 0.9);
  EXPECT_DOUBLE_EQ(cfg.expert.weights.progress, 0.5);
  EXPECT_EQ(cfg.medium.prior, "");
  EXPECT_EQ(cfg.expert.prior, "data/priors/hopper.yaml");  // as written: project-relative
  EXPECT_DOUBLE_EQ(cfg.expert.planner.residual_decay, 0.5);
  std::remove(path.c_str());
}

TEST(PoolGenerate, D4rlScoreUsesTheReferenceReturns) {
  EXPECT_NEAR(robots::d4rlScore("hopper", -20.272305), 0.0, 1e-9);
  EXPECT_NEAR(robots::d4rlScore("hopper", 3234.3), 100.0, 1e-9);
  EXPECT_NEAR(robots::d4rlScore("ant", (-325.6 + 3879.7) / 2), 50.0, 1e-9);
  EXPECT_THROW(robots::d4rlScore("humanoid", 0), Error);
}

}  // namespace
}  // namespace prec::world
