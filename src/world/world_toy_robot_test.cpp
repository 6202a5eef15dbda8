// A fifth robot from a fixture MJCF, registered by this test alone: makeEnv, reset, step and
// the users' descriptors all find it through the registry, with no other file naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <mujoco/mujoco.h>

#include "robots/robot_info.h"
#include "users/descriptors.h"
#include "util/error.h"
#include "world/env.h"
#include "world/robot_registry.h"

namespace prec::world {
namespace {

constexpr const char* kToy = "toy_walker";
constexpr double kMinZ = 0.5;
constexpr int kSteps = 40;
constexpr double kRateTau = 0.1;

std::string fixtureXml() {
  const auto path = std::filesystem::path(__FILE__).parent_path() / "test_fixtures/toy_walker.xml";
  std::ifstream in(path);
  if (!in) throw Error(msg("cannot read ", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

robots::RobotInfo toyInfo(const std::string& name, int joints) {
  robots::RobotInfo info = robots::planarRobotInfo(name, joints);
  info.order = 10;
  info.d4rl_random = 0;
  info.d4rl_expert = 100;
  info.descriptor_family = robots::DescriptorFamily::kGait;
  return info;
}

RobotSpec toySpec(const std::string& name) {
  RobotSpec spec = planarWalkerSpec(name, fixtureXml());
  spec.healthy = [](const mjModel*, const mjData* d) { return d->qpos[1] > kMinZ; };
  return spec;
}

// Registered once per process: registration is global and refuses a second time.
void registerToy() {
  static const bool done = [] {
    registerRobot(toyInfo(kToy, 2), toySpec(kToy));
    return true;
  }();
  (void)done;
}

TEST(WorldToyRobot, RegistersBesideTheFourRobots) {
  registerToy();
  const std::vector<std::string> names = robots::robotNames();
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names.back(), kToy);
  EXPECT_EQ(robots::robotInfo(kToy).obs_dim, 9);
  EXPECT_THROW(registerRobot(toyInfo(kToy, 2), toySpec(kToy)), Error);  // taken
  EXPECT_THROW(registerRobot(toyInfo("toy_a", 2), toySpec("toy_b")), Error);
  EXPECT_FALSE(robots::isRobot("toy_a"));
}

TEST(WorldToyRobot, ModelDimsMustMatchTheInfo) {
  registerToy();
  registerRobot(toyInfo("toy_three_joints", 3), toySpec("toy_three_joints"));
  try {
    makeEnv("toy_three_joints");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "robot 'toy_three_joints': its model gives obs_dim 9 / act_dim 2, its RobotInfo "
                 "says 11 / 3");
  }
}

TEST(WorldToyRobot, ResetStepAndDescribe) {
  registerToy();
  auto env = makeEnv(kToy);
  EXPECT_EQ(env->name(), kToy);
  ASSERT_EQ(env->obsDim(), 9);
  ASSERT_EQ(env->actDim(), 2);
  const Eigen::VectorXd first = env->reset(7);
  EXPECT_EQ(first, env->reset(7));  // seeded
  EXPECT_NE(first, env->reset(8));

  // A rollout of a periodic gait; the descriptors' inputs are also taken from the simulator
  // state itself, so the check below does not rely on the observation layout it tests.
  env->reset(7);
  const robots::RobotInfo& info = robots::robotInfo(kToy);
  std::vector<float> obs, act;
  double energy = 0, posture = 0;
  for (int t = 0; t < kSteps; ++t) {
    const Eigen::VectorXd o = env->observation();
    const mjData* d = env->data();
    Eigen::VectorXd a(2);
    a << 0.6 * std::sin(0.3 * t), -0.4 * std::cos(0.3 * t);
    for (int j = 0; j < 2; ++j)
      energy += std::abs(float(a[j]) * float(std::clamp(d->qvel[3 + j], -10.0, 10.0))) / 2;
    const double pitch = float(d->qpos[2]), rate = float(std::clamp(d->qvel[2], -10.0, 10.0));
    posture += pitch * pitch + kRateTau * kRateTau * rate * rate;
    EXPECT_EQ(o[info.range(robots::kTorsoZ).start], d->qpos[1]);
    obs.insert(obs.end(), o.data(), o.data() + o.size());
    act.insert(act.end(), a.data(), a.data() + a.size());
    const StepResult r = env->step(a);
    ASSERT_FALSE(r.terminated) << "step " << t;
    EXPECT_TRUE(std::isfinite(r.reward));
  }

  users::DescriptorConfig p;
  p.env = kToy;
  p.names = {"energy_efficiency", "postural_stability", "gait_regularity"};
  p.squash = {users::Squash{0, 1}, users::Squash{0, 1}, users::Squash{0, 1}};
  p.eps = 1e-3;
  p.rate_tau = kRateTau;
  users::SegmentView seg{obs.data(), act.data(), kSteps, 9, 2};
  const Eigen::Vector3d raw = users::rawDescriptors(p, seg, users::uniformWeights(kSteps));
  EXPECT_NEAR(raw[0], energy / kSteps, 1e-6 * (1 + energy / kSteps));
  EXPECT_NEAR(raw[1], std::sqrt(posture / kSteps), 1e-6);
  EXPECT_GT(raw[0], 0);
  const Eigen::Vector3d phi = users::describe(p, seg);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(phi[c], 0.0);
    EXPECT_LT(phi[c], 1.0);
  }
}

}  // namespace
}  // namespace prec::world
