// Speed of one IQL update (IqlTrainer::step: V, twin Q + targets, actor) at Hopper (obs 11,
// act 3) and Ant (27, 8) sizes, batch 256, hidden 3 x 256, one BLAS thread: ms/step, GFLOPS
// (GEMM FLOPs only, IqlTrainer::flopsPerStep) and the fraction of a 256^3 sgemm peak measured
// warm in this process (nn::warmBlas first; the best of a timed loop before the runs and of
// the peak benchmark). A step above 100% of the peak means the peak is wrong: the program
// says so on stderr and exits 1. scripts/bench.d/iql compares it with the PyTorch peer.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "nn/blas.h"
#include "nn/gemm.h"
#include "policy/iql.h"
#include "util/config.h"

namespace prec::policy {
namespace {

using Clock = std::chrono::steady_clock;
double gPeakGflops = 0;
std::vector<std::string> gAbovePeak;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double sgemmGflops(double minSeconds) {
  const nn::Matrix A = nn::Matrix::Random(256, 256), B = nn::Matrix::Random(256, 256);
  nn::Matrix C(256, 256);
  for (int i = 0; i < 20; ++i) nn::gemm<float>(A, false, B, false, C);
  long iters = 0;
  const auto start = Clock::now();
  while (seconds(start) < minSeconds) {
    for (int i = 0; i < 50; ++i) nn::gemm<float>(A, false, B, false, C);
    iters += 50;
  }
  benchmark::DoNotOptimize(C.data());
  return 2.0 * 256 * 256 * 256 * double(iters) / seconds(start) / 1e9;
}

// 100k random transitions of the given dims (the update's cost does not depend on the data).
IqlDataset randomDataset(int obs, int act) {
  const nn::Index n = 100000;
  IqlDataset d;
  d.states = nn::Matrix::Random(obs, n);
  d.next_states = nn::Matrix::Random(obs, n);
  d.actions = nn::Matrix::Random(act, n);
  d.rewards = nn::Matrix::Random(1, n);
  d.terminals = nn::Matrix::Zero(1, n);
  return d;
}

IqlConfig paperConfig() {
  const Config config = Config::load(std::string(PREC_TEST_ROOT) + "/config/paper.yaml");
  IqlConfig c = iqlConfigFrom(config.section("iql"));
  c.reward_scaling = "none";  // the random dataset has no episodes
  return c;
}

void BM_SgemmPeak256(benchmark::State& state) {
  const nn::Matrix A = nn::Matrix::Random(256, 256), B = nn::Matrix::Random(256, 256);
  nn::Matrix C(256, 256);
  const auto start = Clock::now();
  for (auto _ : state) {
    nn::gemm<float>(A, false, B, false, C);
    benchmark::DoNotOptimize(C.data());
  }
  const double gflops = 2.0 * 256 * 256 * 256 * double(state.iterations()) / seconds(start) / 1e9;
  gPeakGflops = std::max(gPeakGflops, gflops);
  state.counters["GFLOPS"] = gflops;
  state.counters["pct_peak"] = 100.0 * gflops / gPeakGflops;
}

void BM_IqlStep(benchmark::State& state) {
  const int obs = int(state.range(0)), act = int(state.range(1));
  IqlTrainer trainer(randomDataset(obs, act), paperConfig());
  trainer.runSteps(20);  // workspaces touched, caches warm
  const auto start = Clock::now();
  for (auto _ : state) trainer.step();
  const double wall = seconds(start);
  const double steps = double(state.iterations());
  const double gflops = trainer.flopsPerStep() * steps / wall / 1e9;
  const double pct = 100.0 * gflops / gPeakGflops;
  state.counters["ms_per_step"] = 1000.0 * wall / steps;
  state.counters["GFLOPS"] = gflops;
  state.counters["GFLOP_per_step"] = trainer.flopsPerStep() / 1e9;
  state.counters["pct_peak"] = pct;
  state.counters["peak_GFLOPS"] = gPeakGflops;
  if (pct > 100.0) {
    const std::string what = "BM_IqlStep/" + std::to_string(obs) + "/" + std::to_string(act) +
                             ": " + std::to_string(pct) + "% of the sgemm peak: the peak is wrong";
    gAbovePeak.push_back(what);
    state.SkipWithError(what.c_str());
  }
}

BENCHMARK(BM_SgemmPeak256)->MinTime(1.0)->UseRealTime();
BENCHMARK(BM_IqlStep)
    ->Args({11, 3})
    ->Args({27, 8})
    ->MinTime(3.0)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace prec::policy

int main(int argc, char** argv) {
  prec::nn::warmBlas();
  prec::nn::setBlasThreads(1);
  prec::policy::gPeakGflops = prec::policy::sgemmGflops(1.0);
  std::fprintf(stderr, "BLAS: %s, 1 thread; warm 256^3 sgemm peak %.1f GFLOPS\n",
               prec::nn::blasConfig(), prec::policy::gPeakGflops);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const std::string& what : prec::policy::gAbovePeak)
    std::fprintf(stderr, "ABOVE PEAK: %s\n", what.c_str());
  return prec::policy::gAbovePeak.empty() ? 0 : 1;
}
