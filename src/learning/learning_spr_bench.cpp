// One SPR epoch (paper sizes: encoder 14-256-256-128 dropout 0.1, predictor 128-256-11, AdamW,
// batch 1024) on 100k random transitions with Hopper's dims (obs 11, act 3), the same work
// as the PyTorch peer's `iql_step_torch.py spr`. Reports wall seconds per epoch (the figure
// compared with the peer) and process CPU seconds (robust on a shared machine).
#include <benchmark/benchmark.h>

#include <ctime>
#include <random>

#include "learning/spr.h"
#include "nn/blas.h"

namespace prec::learning {
namespace {

double processCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void BM_SprEpoch(benchmark::State& state) {
  nn::setBlasThreads(int(state.range(0)));
  const nn::Index n = 100000;
  std::mt19937_64 rng(0);
  std::normal_distribution<float> normal(0.f, 1.f);
  auto draw = [&](nn::Index r) {
    nn::Matrix m(r, n);
    for (nn::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
    return m;
  };
  const nn::Matrix s = draw(11), a = draw(3), next = draw(11);
  const SprConfig config =
      sprConfigFrom(Config::load(std::string(PREC_TEST_ROOT) + "/config/paper.yaml").section("spr"));
  SprTrainer trainer({s, a, next}, config);
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = processCpuSeconds();
    benchmark::DoNotOptimize(trainer.runEpoch());
    cpu += processCpuSeconds() - c0;
  }
  const double iters = double(state.iterations());
  state.counters["cpu_s_per_epoch"] = cpu / iters;
  state.counters["GFLOP_per_epoch"] = trainer.flopsPerEpoch() / 1e9;
  state.counters["threads"] = double(state.range(0));
}

BENCHMARK(BM_SprEpoch)->Arg(2)->Arg(1)->Iterations(2)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace prec::learning

BENCHMARK_MAIN();
