#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "util/error.h"
#include "world/behaviour_mpc.h"
#include "world/behaviour_random.h"
#include "world/planner_mppi.h"
#include "world/rollout_workers.h"

namespace prec::world {
namespace {

TEST(RolloutWorkers, RunsEveryIndexExactlyOnceOnEveryCall) {
  RolloutWorkers workers(2);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(37);
    workers.run(37, [&](int i, int w) {
      EXPECT_GE(w, 0);
      EXPECT_LT(w, 2);
      hits[i]++;
    });
    for (auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
}

TEST(RandomBehaviour, StaysInCtrlRangeAndRepeatsForASeed) {
  auto env = makeEnv("walker2d");
  RandomBehaviour b(*env);
  std::vector<double> lo, hi;
  ctrlRange(env->model(), &lo, &hi);
  b.beginEpisode(5);
  std::vector<Eigen::VectorXd> first;
  double spread = 0;
  for (int t = 0; t < 200; ++t) {
    first.push_back(b.act(*env));
    for (int j = 0; j < first.back().size(); ++j) {
      EXPECT_GE(first.back()[j], lo[j]);
      EXPECT_LE(first.back()[j], hi[j]);
      spread = std::max(spread, std::abs(first.back()[j]));
    }
  }
  EXPECT_GT(spread, 0.9) << "uniform draws should reach near the ctrl limits";
  b.beginEpisode(5);
  for (int t = 0; t < 200; ++t) EXPECT_EQ(b.act(*env), first[t]);
}

PlannerConfig tinyPlanner(int threads) {
  PlannerConfig s;
  s.horizon = 20;
  s.knots = 3;
  s.samples = 12;
  s.noise = 0.4;
  s.temperature = 0.0;
  s.substeps = 2;
  s.euler = true;
  s.threads = threads;
  return s;
}

TaskWeights hopperWeights() {
  TaskWeights w;
  w.vel = 1;
  w.height = 20;
  w.upright = 10;
  w.ctrl = 0.01;
  w.smooth = 0.02;
  w.fall_penalty = 50;
  return w;
}

// Actions of the planner over `steps` env steps from reset(seed).
std::vector<Eigen::VectorXd> planTrajectory(int threads, int steps, bool* fell = nullptr) {
  auto env = makeEnv("hopper");
  env->reset(3);
  MppiPlanner planner(env->model(), env->dt(), tinyPlanner(threads));
  planner.reset(11);
  PlannerTask task("hopper", hopperWeights(), TaskStyle{0.8, 1.1, 0, 1, 1});
  std::vector<Eigen::VectorXd> actions;
  for (int t = 0; t < steps; ++t) {
    actions.push_back(planner.act(env->data(), task));
    StepResult r = env->step(actions.back());
    if (r.terminated) {
      if (fell) *fell = true;
      break;
    }
  }
  return actions;
}

TEST(MppiPlanner, IsDeterministicWhateverTheThreadCount) {
  auto one = planTrajectory(1, 25);
  auto two = planTrajectory(2, 25);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t t = 0; t < one.size(); ++t) EXPECT_EQ(one[t], two[t]) << "step " << t;
}

TEST(MppiPlanner, KeepsTheHopperUpLongerThanRandomActions) {
  auto env = makeEnv("hopper");
  RandomBehaviour random(*env);
  int random_len = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    env->reset(seed);
    random.beginEpisode(seed);
    int t = 0;
    while (t < 100 && !env->step(random.act(*env)).terminated) ++t;
    random_len = std::max(random_len, t);
  }
  bool fell = false;
  auto planned = planTrajectory(2, 100, &fell);
  EXPECT_LT(random_len, 60) << "random actions should topple the hopper quickly";
  EXPECT_FALSE(fell) << "the planner fell after " << planned.size() << " steps";
}

TEST(PlannerTask, MaxTiltFlagsAFlippedCheetah) {
  auto env = makeEnv("halfcheetah");
  env->reset(0);
  mjData* d = env->data();
  TaskWeights w;
  w.upright = 1;
  PlannerTask lenient("halfcheetah", w, TaskStyle{});
  w.max_tilt = 0.8;
  PlannerTask strict("halfcheetah", w, TaskStyle{});
  EXPECT_FALSE(strict.overTilted(d));
  d->qpos[2] = 3.1;  // on its back
  EXPECT_TRUE(lenient.healthy(env->model(), d)) << "halfcheetah's own rule never fails";
  EXPECT_TRUE(strict.healthy(env->model(), d)) << "max_tilt is the planner's, not the env's";
  EXPECT_FALSE(lenient.overTilted(d));
  EXPECT_TRUE(strict.overTilted(d));
  // The upright term grows with the tilt.
  std::vector<double> u(6, 0.0);
  const double flipped =
      lenient.stepCost(env->model(), d, d->qpos[0], env->dt(), u.data(), u.data());
  d->qpos[2] = 0.1;
  const double level = lenient.stepCost(env->model(), d, d->qpos[0], env->dt(), u.data(), u.data());
  EXPECT_GT(flipped, level);
}

TEST(MppiPlanner, RejectsBadSettings) {
  auto env = makeEnv("hopper");
  PlannerConfig s = tinyPlanner(1);
  s.knots = 1;
  EXPECT_THROW(MppiPlanner(env->model(), env->dt(), s), Error);
}

TEST(MpcBehaviour, DrawsAStyleInsideTheConfiguredRangesPerEpisode) {
  auto env = makeEnv("hopper");
  MpcBehaviourConfig s;
  s.planner = tinyPlanner(1);
  s.weights = hopperWeights();
  s.speed = {0.5, 1.5};
  s.lean = {-0.1, 0.1};
  s.ctrl_scale = {0.5, 2};
  s.smooth_scale = {1, 1};
  MpcBehaviour b(*env, s);
  double lo = 1e9, hi = -1e9;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    b.beginEpisode(seed);
    const TaskStyle& st = b.style();
    EXPECT_GE(st.target_speed, 0.5);
    EXPECT_LE(st.target_speed, 1.5);
    EXPECT_GE(st.ctrl_scale, 0.5);
    EXPECT_LE(st.ctrl_scale, 2.0);
    EXPECT_DOUBLE_EQ(st.smooth_scale, 1.0);
    lo = std::min(lo, st.target_speed);
    hi = std::max(hi, st.target_speed);
  }
  EXPECT_GT(hi - lo, 0.5) << "target speeds should vary between episodes";
  b.beginEpisode(7);
  double first = b.style().target_speed;
  b.beginEpisode(8);
  b.beginEpisode(7);
  EXPECT_EQ(b.style().target_speed, first);
}

}  // namespace
}  // namespace prec::world
