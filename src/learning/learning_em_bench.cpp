// One leaky-EM iteration (E-step + epochs_per_iteration epochs of every head, K = 3, the
// seed's head sizes) at N users x 50 labels on synthetic 128-d features, against the FLOP
// bound (counted FLOPs / measured GEMM peak of this machine, BM_GemmPeak below).
// Labels point into a pool-sized set of segments (2,000 x 50 steps), as real labels do, so
// the feature cache stays bounded by the pool: its bytes are reported as a counter.
//   args: {users, epochs per iteration}
#include <benchmark/benchmark.h>

#include "learning/leaky_em.h"
#include "learning/synthetic_labels.h"

namespace prec::learning {
namespace {

constexpr int kSegments = 2000, kT = 50, kDim = 128, kK = 3, kLabels = 50;

void BM_GemmPeak(benchmark::State& state) {
  const int n = 256;
  nn::Matrix a = nn::Matrix::Random(n, n), b = nn::Matrix::Random(n, n), c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOPS"] =
      benchmark::Counter(2.0 * n * n * n * state.iterations(), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1000);
}
BENCHMARK(BM_GemmPeak)->Unit(benchmark::kMicrosecond);

void BM_EmIteration(benchmark::State& state) {
  SyntheticSpec spec;
  spec.users = static_cast<int>(state.range(0));
  spec.labels_per_user = kLabels;
  spec.groups = 3;
  spec.segments = kSegments;
  spec.segment_length = kT;
  spec.feature_dim = kDim;
  const SyntheticSet s = makeSyntheticSet(spec);
  const int epochs = static_cast<int>(state.range(1));
  RewardHeads heads(RewardHeadConfig{}, kDim, kK, 1);
  std::vector<int> z(spec.users);
  for (int i = 0; i < spec.users; ++i) z[i] = i % kK;
  const Eigen::VectorXd log_rho = uniformLogPrior(kK);
  for (auto _ : state) {
    const Eigen::MatrixXd ll = heads.userLogLikelihood(s.data);  // E-step
    z = hardAssignment(ll, log_rho);
    benchmark::DoNotOptimize(leakyMStep(s.data, heads, z, 0.05, epochs, 3));  // M-step
  }
  const double transitions = double(spec.users) * kLabels * kT;
  const int members = kK * heads.ensembleSize();
  // Counted FLOPs: training fwd+bwd on every labelled transition per head member and epoch,
  // plus the E-step's forward over the cached segments.
  const double fwd = 2.0 * heads.head(0).member(0).macsPerSample();
  const double flops =
      members * (epochs * transitions * heads.trainFlopsPerStep() + double(kSegments) * kT * fwd);
  state.counters["time_per_labelled_transition"] = benchmark::Counter(
      transitions * state.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
  state.counters["GFLOP_per_iter"] = flops / 1e9;
  // Rates use the real time (UseRealTime); on a shared machine compare GFLOP_per_iter with the
  // CPU time column instead (the bench runs single-threaded, OPENBLAS_NUM_THREADS=1).
  state.counters["GFLOPS"] = benchmark::Counter(
      flops * state.iterations(), benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
  state.counters["cache_MB"] = double(s.data.features.size()) * sizeof(float) / 1e6;
}
BENCHMARK(BM_EmIteration)
    ->Args({300, 3})
    ->Args({1000, 3})
    ->Args({3000, 3})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace prec::learning

BENCHMARK_MAIN();
