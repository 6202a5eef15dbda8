// Forward+backward GFLOPS of the nn MLPs at the seed's layer sizes, against the machine's
// GEMM peak measured in the same run (a 256x256x256 sgemm through the same BLAS).
//   SPR   encoder 14-256-256-128 (dropout 0.1) + predictor 128-256-11, batch 1024
//   heads ensemble of 3 x 128-128-128-1 (dropout 0.1), 256 segments x 50 steps = 12800 columns
//   IQL   14-256-256-256-1, batch 256
// FLOPs count the GEMMs only: forward 2·macs, backward 2·macs (dW) + 2·macs (dX) per sample,
// minus the first layer's dX, which nobody needs. Bias, ReLU, dropout and AdamW are extra
// work the counters do not credit. Counter pct_peak = GFLOPS / peak GFLOPS (same threads).
// The machine is shared, so each figure also comes per process-CPU-second (GFLOPS_cpu,
// pct_peak_cpu against the peak measured the same way): that ratio does not move with load.
// The peak is measured warm (setBlasThreads runs nn::warmBlas first; a cold OpenBLAS on AVX2
// runs single-thread sgemm 2-3.5x slow) and is the best 256^3 figure of the run (measured
// before the runs, by BM_SgemmPeak256, and again after any run that beats it). A step
// above 100% of it means the peak is wrong: that run fails and the program exits 1. The wall
// ratio compares moments of different load, so it fails only on a quiet machine (1-minute
// load average below kQuietLoad); on a loaded one it prints a warning instead.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "nn/adamw.h"
#include "nn/blas.h"
#include "nn/ensemble.h"
#include "nn/losses.h"
#include "nn/mlp.h"
#include "util/load_average.h"

namespace prec::nn {
namespace {

using Clock = std::chrono::steady_clock;
struct Peak {
  double wall = 0, cpu = 0;  // GFLOPS per wall second and per process-CPU second
};
std::map<int, Peak> gPeak;            // BLAS threads -> best measured 256^3 sgemm
std::vector<std::string> gAbovePeak;  // runs that beat the peak (a measurement error)
constexpr double kQuietLoad = 0.5;

double cpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Timer {
  Clock::time_point wall = Clock::now();
  double cpu = cpuSeconds();
};

Peak sgemmGflops(int threads, double seconds) {
  setBlasThreads(threads);
  const Index n = 256;
  Matrix A = Matrix::Random(n, n), B = Matrix::Random(n, n), C(n, n);
  for (int i = 0; i < 20; ++i) C.noalias() = A * B;
  long iters = 0;
  const Timer start;
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int i = 0; i < 50; ++i) C.noalias() = A * B;
    iters += 50;
    elapsed = std::chrono::duration<double>(Clock::now() - start.wall).count();
  }
  benchmark::DoNotOptimize(C.data());
  const double flops = 2.0 * n * n * n * iters;
  return {flops / elapsed / 1e9, flops / (cpuSeconds() - start.cpu) / 1e9};
}

double trainFlops(const Mlp& net, Index batch, bool inputGrad) {
  const double macs = double(net.macsPerSample());
  const double first = double(net.config().sizes[0]) * net.config().sizes[1];
  return double(batch) * (6.0 * macs - (inputGrad ? 0.0 : 2.0 * first));
}

void report(benchmark::State& state, const char* bench, double flopsPerIter, const Timer& start,
            int threads) {
  const double flops = flopsPerIter * double(state.iterations());
  const double wall = std::chrono::duration<double>(Clock::now() - start.wall).count();
  const double cpu = cpuSeconds() - start.cpu;
  Peak& peak = gPeak[threads];
  if (flops / wall / 1e9 > peak.wall || flops / cpu / 1e9 > peak.cpu) {
    // Above the peak: measure it again now (the shared host's clock and load drift), keep the
    // best, and judge against that.
    for (int trial = 0; trial < 3; ++trial) {
      const Peak p = sgemmGflops(threads, 0.1);
      peak.wall = std::max(peak.wall, p.wall);
      peak.cpu = std::max(peak.cpu, p.cpu);
    }
  }
  const double pct = 100.0 * flops / wall / 1e9 / peak.wall;
  const double pct_cpu = 100.0 * flops / cpu / 1e9 / peak.cpu;
  state.counters["GFLOPS"] = flops / wall / 1e9;
  state.counters["pct_peak"] = pct;
  state.counters["GFLOPS_cpu"] = flops / cpu / 1e9;
  state.counters["pct_peak_cpu"] = pct_cpu;
  state.counters["threads"] = threads;
  const double load = loadAverage1();
  const bool quiet = load >= 0 && load < kQuietLoad;
  if (pct_cpu > 100.0 || (pct > 100.0 && quiet)) {
    const std::string what = std::string(bench) + " (" + std::to_string(threads) +
                             " threads): " + std::to_string(pct) + "% of peak (" +
                             std::to_string(pct_cpu) + "% per CPU-s) is above 100%";
    gAbovePeak.push_back(what);
    state.SkipWithError(what.c_str());
  } else if (pct > 100.0) {
    std::fprintf(stderr,
                 "WARNING: %s (%d threads): %.0f%% of the wall peak at load %.2f: the peak was "
                 "measured under other load; read pct_peak_cpu (%.0f%%)\n",
                 bench, threads, pct, load, pct_cpu);
  }
}

// The peak run itself raises the peak when it beats the figure measured before the runs.
void raisePeak(int threads, const Timer& start, double flops) {
  const double wall = std::chrono::duration<double>(Clock::now() - start.wall).count();
  Peak& p = gPeak[threads];
  p.wall = std::max(p.wall, flops / wall / 1e9);
  p.cpu = std::max(p.cpu, flops / (cpuSeconds() - start.cpu) / 1e9);
}

void BM_SgemmPeak256(benchmark::State& state) {
  const int threads = int(state.range(0));
  setBlasThreads(threads);
  Matrix A = Matrix::Random(256, 256), B = Matrix::Random(256, 256), C(256, 256);
  const Timer start;
  for (auto _ : state) {
    C.noalias() = A * B;
    benchmark::DoNotOptimize(C.data());
  }
  const double flops = 2.0 * 256 * 256 * 256;
  raisePeak(threads, start, flops * double(state.iterations()));
  report(state, "BM_SgemmPeak256", flops, start, threads);
}

// One SPR step: encoder + predictor forward (dropout on), MSE, backward; with AdamW if arg 1.
void BM_SprStep(benchmark::State& state) {
  const int threads = int(state.range(0));
  const bool adam = state.range(1) != 0;
  setBlasThreads(threads);
  const Index B = 1024;
  Mlp enc(MlpConfig{{14, 256, 256, 128}, 0.1}, 1), pred(MlpConfig{{128, 256, 11}}, 2);
  AdamW oe({3e-4, 1e-4}, enc.numParams()), op({3e-4, 1e-4}, pred.numParams());
  const Matrix x = Matrix::Random(14, B), y = Matrix::Random(11, B);
  Matrix d(11, B);
  enc.reserve(B);
  pred.reserve(B, true);
  auto step = [&] {
    const ConstRef z = enc.forward(x, true);
    const ConstRef p = pred.forward(z, true);
    benchmark::DoNotOptimize(mseLoss<float>(p, y, d));
    enc.backward(pred.backward(d, true));
    if (adam) {
      oe.step(enc);
      op.step(pred);
    }
  };
  step();  // warm-up: first touch of the workspaces is not timed
  const Timer start;
  for (auto _ : state) step();
  report(state, "BM_SprStep", trainFlops(enc, B, false) + trainFlops(pred, B, true), start,
         threads);
}

// One reward-head step: ensemble of 3 over 256 segments x 50 steps, segment mean, BCE.
// args: {BLAS threads, column chunk of the depth-first pass (0 = the default)}.
void BM_HeadStep(benchmark::State& state) {
  const int threads = int(state.range(0));
  setBlasThreads(threads);
  const Index segments = 256, T = 50, n = segments * T;
  Ensemble ens(MlpConfig{{128, 128, 128, 1}, 0.1}, 3, 3);
  for (int m = 0; m < ens.size(); ++m) ens.member(m).setChunk(Index(state.range(1)));
  const Matrix x = Matrix::Random(128, n);
  Vector labels = Vector::Ones(segments), weights = Vector::Ones(segments);
  Matrix score(1, segments), dScore(1, segments), dStep(1, n);
  ens.reserve(n);
  auto step = [&] {
    segmentMeanForward<float>(ens.forward(x, true), T, score);
    benchmark::DoNotOptimize(bceWithLogits<float>(score, labels, weights, dScore));
    segmentMeanBackward<float>(dScore, T, dStep);
    ens.backward(dStep);
  };
  step();
  const Timer start;
  for (auto _ : state) step();
  report(state, "BM_HeadStep",
         3 * trainFlops(ens.member(0), n, true) - 3 * 2.0 * 128 * 128 * double(n), start, threads);
}

// The same step as the M-step runs it (learning/reward_heads): each member reads the shared
// minibatch in place (forwardNoCopy), its own segment mean / BCE / backward, no dX of the
// first layer. Counted FLOPs as above.
void BM_HeadStepNoCopy(benchmark::State& state) {
  const int threads = int(state.range(0));
  setBlasThreads(threads);
  const Index segments = 256, T = 50, n = segments * T;
  Ensemble ens(MlpConfig{{128, 128, 128, 1}, 0.1}, 3, 3);
  const Matrix x = Matrix::Random(128, n);
  Vector labels = Vector::Ones(segments), weights = Vector::Ones(segments);
  Matrix score(1, segments), dScore(1, segments), dStep(1, n);
  auto step = [&] {
    for (int m = 0; m < ens.size(); ++m) {
      Mlp& net = ens.member(m);
      segmentMeanForward<float>(net.forwardNoCopy(x, true), T, score);
      benchmark::DoNotOptimize(bceWithLogits<float>(score, labels, weights, dScore));
      segmentMeanBackward<float>(dScore, T, dStep);
      net.backward(dStep);
    }
  };
  step();
  const Timer start;
  for (auto _ : state) step();
  report(state, "BM_HeadStepNoCopy", 3 * trainFlops(ens.member(0), n, false), start, threads);
}

// One IQL-sized network step (one of the Q/V nets): 14-256-256-256-1 at batch 256.
void BM_IqlNetStep(benchmark::State& state) {
  const int threads = int(state.range(0));
  setBlasThreads(threads);
  const Index B = 256;
  Mlp net(MlpConfig{{14, 256, 256, 256, 1}}, 4);
  const Matrix x = Matrix::Random(14, B), y = Matrix::Random(1, B);
  Matrix d(1, B);
  net.reserve(B);
  auto step = [&] {
    benchmark::DoNotOptimize(mseLoss<float>(net.forward(x, true), y, d));
    net.backward(d);
  };
  step();
  const Timer start;
  for (auto _ : state) step();
  report(state, "BM_IqlNetStep", trainFlops(net, B, false), start, threads);
}

BENCHMARK(BM_SgemmPeak256)->Arg(1)->Arg(2)->MinTime(0.3);
BENCHMARK(BM_SprStep)->Args({1, 0})->Args({2, 0})->Args({2, 1})->MinTime(0.5);
BENCHMARK(BM_HeadStep)->Args({1, 0})->Args({2, 0})->MinTime(1.0);
// Chunk sweep, single thread (the EM benchmark's setting).
BENCHMARK(BM_HeadStep)->Args({1, 256})->Args({1, 512})->Args({1, 2048})->MinTime(1.0);
BENCHMARK(BM_HeadStepNoCopy)->Arg(1)->MinTime(1.0);
BENCHMARK(BM_IqlNetStep)->Arg(1)->Arg(2)->MinTime(0.3);

}  // namespace
}  // namespace prec::nn

int main(int argc, char** argv) {
  using prec::nn::gPeak;
  const int defaultThreads = prec::nn::blasThreads();
  // The best of five short trials per thread count: the machine is shared.
  for (int threads : {1, 2})
    for (int trial = 0; trial < 5; ++trial) {
      const auto p = prec::nn::sgemmGflops(threads, 0.1);
      gPeak[threads].wall = std::max(gPeak[threads].wall, p.wall);
      gPeak[threads].cpu = std::max(gPeak[threads].cpu, p.cpu);
    }
  prec::nn::setBlasThreads(defaultThreads);
  std::printf("BLAS: %s\n", prec::nn::blasConfig());
  std::printf(
      "GEMM peak (256^3 sgemm, warm, before the runs): 1 thread %.1f GFLOPS (%.1f per CPU-s), "
      "2 threads %.1f GFLOPS (%.1f per CPU-s)\n",
      gPeak[1].wall, gPeak[1].cpu, gPeak[2].wall, gPeak[2].cpu);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!prec::nn::gAbovePeak.empty()) {
    std::fprintf(stderr, "FAIL: %zu run(s) above 100%% of the measured GEMM peak:\n",
                 prec::nn::gAbovePeak.size());
    for (const auto& what : prec::nn::gAbovePeak) std::fprintf(stderr, "  %s\n", what.c_str());
    return 1;
  }
  return 0;
}
