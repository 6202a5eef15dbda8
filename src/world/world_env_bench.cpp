// Env::step against a raw ctrl + frame_skip x mj_step + mj_rnePostConstraint loop on the same
// model, same actions and same reset period, so the difference is the Env's own overhead
// (action checks, clipping, observation, reward, health). scripts/bench.d/world prints the
// ratio from this executable's JSON output.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include <mujoco/mujoco.h>

#include "world/env.h"
#include "world/mujoco_handles.h"

namespace prec::world {
namespace {

constexpr int kEpisode = 1000;  // steps between resets, in both loops
constexpr std::uint64_t kSeed = 1;

std::vector<Eigen::VectorXd> randomActions(int dim) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::VectorXd> actions(kEpisode, Eigen::VectorXd(dim));
  for (auto& a : actions) {
    for (int i = 0; i < dim; ++i) a[i] = u(rng);
  }
  return actions;
}

int frameSkip(const Env& env) {
  return static_cast<int>(env.dt() / env.model()->opt.timestep + 0.5);
}

void BM_EnvStep(benchmark::State& state, const char* name) {
  auto env = makeEnv(name);
  const auto actions = randomActions(env->actDim());
  env->reset(kSeed);
  int t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env->step(actions[t]));
    if (++t == kEpisode) {
      env->reset(kSeed);
      t = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

// What sim_node does when no action arrives: the zero action held, a reset at each episode
// end (the in-process reference of the node benchmark in scripts/bench.d/world).
void BM_EnvStepHeld(benchmark::State& state, const char* name) {
  auto env = makeEnv(name);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env->actDim());
  std::uint64_t seed = kSeed;
  env->reset(seed);
  for (auto _ : state) {
    const StepResult r = env->step(zero);
    if (r.terminated || r.truncated) env->reset(++seed);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RawMjStep(benchmark::State& state, const char* name) {
  auto env = makeEnv(name);  // only for the compiled model, its first state and frame skip
  env->reset(kSeed);
  const mjModel* m = env->model();
  DataPtr d = makeData(m);
  DataPtr start = makeData(m);
  mj_copyData(start.get(), m, env->data());
  mj_copyData(d.get(), m, start.get());
  const int skip = frameSkip(*env);
  const auto actions = randomActions(m->nu);
  int t = 0;
  for (auto _ : state) {
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = actions[t][i];
    for (int k = 0; k < skip; ++k) mj_step(m, d.get());
    mj_rnePostConstraint(m, d.get());
    benchmark::DoNotOptimize(d->qpos[0]);
    if (++t == kEpisode) {
      mj_copyData(d.get(), m, start.get());
      t = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(BM_EnvStepHeld, hopper, "hopper");
BENCHMARK_CAPTURE(BM_EnvStepHeld, walker2d, "walker2d");
BENCHMARK_CAPTURE(BM_EnvStepHeld, halfcheetah, "halfcheetah");
BENCHMARK_CAPTURE(BM_EnvStepHeld, ant, "ant");
BENCHMARK_CAPTURE(BM_EnvStep, hopper, "hopper");
BENCHMARK_CAPTURE(BM_RawMjStep, hopper, "hopper");
BENCHMARK_CAPTURE(BM_EnvStep, walker2d, "walker2d");
BENCHMARK_CAPTURE(BM_RawMjStep, walker2d, "walker2d");
BENCHMARK_CAPTURE(BM_EnvStep, halfcheetah, "halfcheetah");
BENCHMARK_CAPTURE(BM_RawMjStep, halfcheetah, "halfcheetah");
BENCHMARK_CAPTURE(BM_EnvStep, ant, "ant");
BENCHMARK_CAPTURE(BM_RawMjStep, ant, "ant");

}  // namespace
}  // namespace prec::world

BENCHMARK_MAIN();
