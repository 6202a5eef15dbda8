// Dims, masses, action errors, determinism and snapshot/restore for all four robots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <mujoco/mujoco.h>

#include "robots/robot_info.h"
#include "util/error.h"
#include "world/env.h"

namespace prec::world {
namespace {

constexpr double kPi = 3.14159265358979323846;

double capsuleVolume(double radius, double length) {
  return kPi * radius * radius * length + 4.0 / 3.0 * kPi * radius * radius * radius;
}

double totalMass(const mjModel* m) {
  double total = 0;
  for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
  return total;
}

double bodyMass(const mjModel* m, const char* body) {
  const int id = mj_name2id(m, mjOBJ_BODY, body);
  EXPECT_GE(id, 0) << body;
  return id >= 0 ? m->body_mass[id] : 0;
}

Eigen::VectorXd randomAction(const Env& env, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd a(env.actDim());
  for (int i = 0; i < a.size(); ++i) a[i] = u(rng);
  return a;
}

bool bitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

struct Dims {
  const char* name;
  int obs, act, nq, nv;
  double timestep, dt;
};

TEST(WorldEnv, DimsAndTimesteps) {
  const Dims table[] = {{"hopper", 11, 3, 6, 6, 0.002, 0.008},
                        {"walker2d", 17, 6, 9, 9, 0.002, 0.008},
                        {"halfcheetah", 17, 6, 9, 9, 0.01, 0.05},
                        {"ant", 27, 8, 15, 14, 0.01, 0.05}};
  for (const Dims& d : table) {
    auto env = makeEnv(d.name);
    EXPECT_EQ(env->name(), d.name);
    EXPECT_EQ(env->obsDim(), d.obs) << d.name;
    EXPECT_EQ(env->actDim(), d.act) << d.name;
    EXPECT_EQ(env->model()->nq, d.nq) << d.name;
    EXPECT_EQ(env->model()->nv, d.nv) << d.name;
    EXPECT_DOUBLE_EQ(env->model()->opt.timestep, d.timestep) << d.name;
    EXPECT_NEAR(env->dt(), d.dt, 1e-12) << d.name;
    EXPECT_EQ(env->maxSteps(), 1000);
    EXPECT_EQ(env->reset(0).size(), d.obs) << d.name;
    EXPECT_EQ(env->step(Eigen::VectorXd::Zero(d.act)).obs.size(), d.obs) << d.name;
  }
  EXPECT_EQ(makeEnv("hopper")->model()->opt.integrator, mjINT_RK4);
  EXPECT_EQ(makeEnv("halfcheetah")->model()->opt.integrator, mjINT_EULER);
  EXPECT_EQ(makeEnv("ant")->model()->opt.integrator, mjINT_RK4);
}

TEST(WorldEnv, MassesMatchFacts) {
  auto hopper = makeEnv("hopper");
  EXPECT_NEAR(totalMass(hopper->model()), 15.82, 0.01 * 15.82);
  EXPECT_NEAR(bodyMass(hopper->model(), "torso"), 3.665, 0.01 * 3.665);
  EXPECT_NEAR(bodyMass(hopper->model(), "thigh"), 4.058, 0.01 * 4.058);
  EXPECT_NEAR(bodyMass(hopper->model(), "leg"), 2.781, 0.01 * 2.781);
  EXPECT_NEAR(bodyMass(hopper->model(), "foot"), 5.316, 0.01 * 5.316);

  auto walker = makeEnv("walker2d");
  EXPECT_NEAR(totalMass(walker->model()), 23.68, 0.01 * 23.68);
  EXPECT_NEAR(bodyMass(walker->model(), "foot"), 3.167, 0.01 * 3.167);
  EXPECT_NEAR(bodyMass(walker->model(), "foot_left"), 3.167, 0.01 * 3.167);

  EXPECT_NEAR(totalMass(makeEnv("halfcheetah")->model()), 14.0, 0.01 * 14.0);

  // Ant: density 5, torso sphere r 0.25, per leg two capsules of 0.2*sqrt(2) and one of
  // 0.4*sqrt(2), radius 0.08 (the model's documented geometry), computed by hand here.
  const double leg =
      2 * capsuleVolume(0.08, 0.2 * std::sqrt(2.0)) + capsuleVolume(0.08, 0.4 * std::sqrt(2.0));
  const double ant_mass = 5 * (4.0 / 3.0 * kPi * std::pow(0.25, 3) + 4 * leg);
  EXPECT_NEAR(totalMass(makeEnv("ant")->model()), ant_mass, 0.01 * ant_mass);
}

TEST(WorldEnv, UnknownEnvNamesTheValue) {
  try {
    makeEnv("humanoid");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("humanoid"), std::string::npos) << e.what();
  }
}

TEST(WorldEnv, BadActionsGetClearErrors) {
  for (const std::string& name : robots::robotNames()) {
    auto env = makeEnv(name);
    env->reset(1);
    const Eigen::VectorXd before = env->observation();
    try {
      env->step(Eigen::VectorXd::Zero(env->actDim() + 1));
      FAIL() << name << ": wrong size accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("size " + std::to_string(env->actDim() + 1)),
                std::string::npos)
          << e.what();
    }
    Eigen::VectorXd nan_action = Eigen::VectorXd::Zero(env->actDim());
    nan_action[1] = std::nan("");
    try {
      env->step(nan_action);
      FAIL() << name << ": NaN accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("action[1]"), std::string::npos) << e.what();
    }
    Eigen::VectorXd inf_action = Eigen::VectorXd::Zero(env->actDim());
    inf_action[0] = INFINITY;
    EXPECT_THROW(env->step(inf_action), Error) << name;
    // A rejected action leaves the state untouched.
    EXPECT_TRUE(bitEqual(env->observation(), before)) << name;
  }
}

TEST(WorldEnv, SameSeedAndActionsAreBitIdentical) {
  for (const std::string& name : robots::robotNames()) {
    auto a = makeEnv(name);
    auto b = makeEnv(name);
    EXPECT_TRUE(bitEqual(a->reset(42), b->reset(42))) << name;
    std::mt19937_64 rng_a(3), rng_b(3);
    for (int t = 0; t < 200; ++t) {
      const StepResult ra = a->step(randomAction(*a, rng_a));
      const StepResult rb = b->step(randomAction(*b, rng_b));
      ASSERT_TRUE(bitEqual(ra.obs, rb.obs)) << name << " step " << t;
      ASSERT_EQ(std::memcmp(&ra.reward, &rb.reward, sizeof(double)), 0) << name << " step " << t;
      ASSERT_EQ(ra.terminated, rb.terminated);
    }
    // Another seed gives another start.
    EXPECT_FALSE(bitEqual(a->reset(42), b->reset(43))) << name;
  }
}

TEST(WorldEnv, ResetNoiseStaysInItsRange) {
  auto hopper = makeEnv("hopper");
  const mjModel* m = hopper->model();
  hopper->reset(5);
  for (int i = 0; i < m->nq; ++i) EXPECT_LE(std::abs(hopper->data()->qpos[i] - m->qpos0[i]), 5e-3);
  for (int i = 0; i < m->nv; ++i) EXPECT_LE(std::abs(hopper->data()->qvel[i]), 5e-3);
  EXPECT_NEAR(hopper->data()->qpos[1], 1.25, 5e-3);  // rootz reads the torso height
}

TEST(WorldEnv, SnapshotRestoreIsExact) {
  for (const std::string& name : robots::robotNames()) {
    auto env = makeEnv(name);
    env->reset(9);
    std::mt19937_64 rng(11);
    for (int t = 0; t < 20; ++t) env->step(randomAction(*env, rng));
    const Snapshot snap = env->snapshot();
    std::vector<Eigen::VectorXd> actions, first;
    for (int t = 0; t < 30; ++t) {
      actions.push_back(randomAction(*env, rng));
      first.push_back(env->step(actions.back()).obs);
    }
    env->restore(snap);
    for (int t = 0; t < 30; ++t) {
      ASSERT_TRUE(bitEqual(env->step(actions[t]).obs, first[t])) << name << " replay " << t;
    }
    // A fresh env restored from the snapshot follows the same trajectory.
    auto other = makeEnv(name);
    other->restore(snap);
    for (int t = 0; t < 30; ++t) {
      ASSERT_TRUE(bitEqual(other->step(actions[t]).obs, first[t])) << name << " other " << t;
    }
    Snapshot bad = snap;
    bad.qpos.pop_back();
    EXPECT_THROW(env->restore(bad), Error) << name;
  }
}

}  // namespace
}  // namespace prec::world
