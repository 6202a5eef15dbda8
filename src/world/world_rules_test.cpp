// Termination, truncation and reward rules of the robots (docs/robots.md), on hand-set states.
#include <gtest/gtest.h>

#include <cmath>

#include <mujoco/mujoco.h>

#include "world/env.h"
#include "world/robot_registry.h"

namespace prec::world {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

// Puts the robot in a chosen state (joints at rest, no velocity unless set).
void setState(Env& env, const std::vector<std::pair<int, double>>& qpos,
              const std::vector<std::pair<int, double>>& qvel) {
  env.reset(0);
  const mjModel* m = env.model();
  mjData* d = env.data();
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0;
  for (auto [i, v] : qpos) d->qpos[i] = v;
  for (auto [i, v] : qvel) d->qvel[i] = v;
  mj_forward(m, d);
}

bool terminatesFrom(const std::string& name, const std::vector<std::pair<int, double>>& qpos,
                    const std::vector<std::pair<int, double>>& qvel = {}) {
  auto env = makeEnv(name);
  setState(*env, qpos, qvel);
  return env->step(Eigen::VectorXd::Zero(env->actDim())).terminated;
}

TEST(WorldRules, HopperHealth) {
  EXPECT_FALSE(terminatesFrom("hopper", {{1, 1.25}}));
  EXPECT_TRUE(terminatesFrom("hopper", {{1, 0.65}}));  // z <= 0.7
  EXPECT_TRUE(terminatesFrom("hopper", {{2, 0.25}}));  // |angle| >= 0.2
  EXPECT_TRUE(terminatesFrom("hopper", {{2, -0.25}}));
  EXPECT_TRUE(terminatesFrom("hopper", {{1, 1.25}}, {{0, 150}}));  // state[2:] includes qvel
  EXPECT_FALSE(terminatesFrom("hopper", {{0, 150}}));              // qpos[0] is not in state[2:]
}

TEST(WorldRules, Walker2dHealth) {
  EXPECT_FALSE(terminatesFrom("walker2d", {{1, 1.25}}));
  EXPECT_TRUE(terminatesFrom("walker2d", {{1, 0.75}}));  // z <= 0.8
  EXPECT_TRUE(terminatesFrom("walker2d", {{1, 2.1}}));   // z >= 2.0
  EXPECT_TRUE(terminatesFrom("walker2d", {{2, 1.1}}));   // angle >= 1
  EXPECT_TRUE(terminatesFrom("walker2d", {{2, -1.1}}));
  EXPECT_FALSE(terminatesFrom("walker2d", {{2, 0.9}}));  // tilted but inside (-1, 1)
}

TEST(WorldRules, AntHealth) {
  EXPECT_FALSE(terminatesFrom("ant", {{2, 0.75}}));
  EXPECT_TRUE(terminatesFrom("ant", {{2, 1.3}}));  // z > 1.0
  // z < 0.2 and non-finite states, on the rule itself (MuJoCo would resolve the penetration).
  auto env = makeEnv("ant");
  const RobotSpec& spec = robotSpec("ant");
  mjData* d = env->data();
  env->reset(0);
  EXPECT_TRUE(spec.healthy(env->model(), d));
  d->qpos[2] = 0.15;
  EXPECT_FALSE(spec.healthy(env->model(), d));
  d->qpos[2] = 0.5;
  d->qvel[3] = std::nan("");
  EXPECT_FALSE(spec.healthy(env->model(), d));
  d->qvel[3] = INFINITY;
  EXPECT_FALSE(spec.healthy(env->model(), d));
}

TEST(WorldRules, HalfCheetahNeverTerminatesAndTruncatesAt1000) {
  auto env = makeEnv("halfcheetah");
  setState(*env, {{2, 3.0}}, {});  // upside down
  EXPECT_FALSE(env->step(Eigen::VectorXd::Zero(6)).terminated);
  env->reset(3);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(6, 0.5);
  for (int t = 1; t < 1000; ++t) {
    const StepResult r = env->step(t % 2 ? a : Eigen::VectorXd(-a));
    ASSERT_FALSE(r.terminated) << t;
    ASSERT_FALSE(r.truncated) << t;
  }
  const StepResult last = env->step(a);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
}

// In flight, with joints at rest and no torque, the body translates at the set x velocity
// (gravity acts along z only), so dx/dt equals that velocity and the reward is known exactly.
struct FlightCase {
  const char* name;
  std::vector<std::pair<int, double>> qpos;
  int vx_index;
  double healthy_reward;
};

TEST(WorldRules, RewardOnHandComputedFlightStep) {
  const double vx = 1.5;
  const FlightCase cases[] = {
      {"hopper", {{1, 1.6}, {3, -0.1}, {4, -0.1}}, 0, 1.0},
      {"walker2d", {{1, 1.6}, {3, -0.1}, {4, -0.1}, {6, -0.1}, {7, -0.1}}, 0, 1.0},
      {"halfcheetah", {{1, 1.0}}, 0, 0.0},
      {"ant",
       {{2, 0.9}, {8, 50 * kDeg}, {10, -50 * kDeg}, {12, -50 * kDeg}, {14, 50 * kDeg}},
       0,
       1.0}};
  for (const FlightCase& c : cases) {
    auto env = makeEnv(c.name);
    setState(*env, c.qpos, {{c.vx_index, vx}});
    const StepResult r = env->step(Eigen::VectorXd::Zero(env->actDim()));
    EXPECT_NEAR(r.reward, vx + c.healthy_reward, 1e-9) << c.name;
    EXPECT_FALSE(r.terminated) << c.name;
  }
}

// The control cost uses the clipped action: 1e-3 * (1 + 1 + 0.25) for Hopper, 0.5 * 8 for
// Ant at full throttle; the forward term is read back from qpos[0].
TEST(WorldRules, ControlCostUsesClippedAction) {
  auto hopper = makeEnv("hopper");
  setState(*hopper, {{1, 1.6}, {3, -0.1}, {4, -0.1}}, {});
  double x0 = hopper->xPosition();
  StepResult r = hopper->step(Eigen::Vector3d(2.0, -3.0, 0.5));
  EXPECT_NEAR(r.reward - (hopper->xPosition() - x0) / hopper->dt(), 1.0 - 2.25e-3, 1e-12);
  EXPECT_DOUBLE_EQ(hopper->data()->ctrl[0], 1.0);
  EXPECT_DOUBLE_EQ(hopper->data()->ctrl[1], -1.0);

  auto ant = makeEnv("ant");
  ant->reset(0);
  x0 = ant->xPosition();
  r = ant->step(Eigen::VectorXd::Constant(8, 7.0));
  EXPECT_NEAR(r.reward - (ant->xPosition() - x0) / ant->dt(), 1.0 - 0.5 * 8, 1e-12);

  auto cheetah = makeEnv("halfcheetah");
  cheetah->reset(0);
  x0 = cheetah->xPosition();
  r = cheetah->step(Eigen::VectorXd::Constant(6, -0.5));
  EXPECT_NEAR(r.reward - (cheetah->xPosition() - x0) / cheetah->dt(), -0.1 * 6 * 0.25, 1e-12);
}

TEST(WorldRules, ObservationLayout) {
  auto hopper = makeEnv("hopper");
  setState(*hopper, {{1, 1.3}, {2, 0.05}}, {{0, 20}, {3, -30}, {4, 4}});
  const Eigen::VectorXd obs = hopper->observation();
  EXPECT_DOUBLE_EQ(obs[0], 1.3);  // qpos[1:], starting at z
  EXPECT_DOUBLE_EQ(obs[1], 0.05);
  EXPECT_DOUBLE_EQ(obs[5], 10);  // qvel clipped to +-10
  EXPECT_DOUBLE_EQ(obs[8], -10);
  EXPECT_DOUBLE_EQ(obs[9], 4);

  auto ant = makeEnv("ant");
  setState(*ant, {{2, 0.6}}, {{0, 20}});
  const Eigen::VectorXd a = ant->observation();
  EXPECT_DOUBLE_EQ(a[0], 0.6);  // qpos[2:], starting at z
  EXPECT_DOUBLE_EQ(a[13], 20);  // qvel not clipped
}

}  // namespace
}  // namespace prec::world
