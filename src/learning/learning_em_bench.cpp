// One leaky-EM iteration (E-step + epochs_per_iteration epochs of every head, K = 3, the
// seed's head sizes) at N users x 50 labels on synthetic 128-d features, against the FLOP
// bound: counted FLOPs / the GEMM peak of this machine measured in the same process (the
// 256^3 sgemm of nn/bench_peak.h, one BLAS thread, per CPU second), right before and right
// after each iteration.
//   args: {users, epochs per iteration, distinct}
//   distinct = 1: one cached segment per label (N x 50 segments x 50 steps x 128 floats: at
//                 N = 3,000 the 7.5M x 128 floats = 3.84 GB); the E-step then runs
//                 over all of them. The content of label m's segment is a copy of a segment
//                 of the 2,000-segment synthetic pool (the labels stay consistent), but every
//                 label owns its own columns, so memory and traffic are those of 7.5M rows.
//   distinct = 0: labels index a pool-sized cache of 2,000 segments (as real labels do).
// All times are CPU seconds of this process (OPENBLAS_NUM_THREADS=1: one thread), measured
// with clock_gettime(CLOCK_PROCESS_CPUTIME_ID); one iteration per N, after an untimed warm-up
// E-step (first touch of the workspaces). Counters:
//   cpu_s, estep_cpu_s, mstep_cpu_s   CPU seconds of the iteration and its two halves
//   us_per_transition                 cpu_s / (N x 50 x 50) in microseconds (linearity goal)
//   GFLOP                             counted GEMM FLOPs (training fwd+bwd + E-step forward)
//   GFLOPS_cpu                        GFLOP / cpu_s
//   peak_before_GFLOPS_cpu, peak_after_GFLOPS_cpu   the sgemm peak just before and just after
//   peak_spread                       |before - after| / the higher: how far the shared host's
//                                     clock moved during the iteration (above 0.1, distrust)
//   ratio_to_bound                    cpu_s / (GFLOP / the higher peak); the goal is <= 1.5
//   segments, cache_MB                distinct cached segments and the cache's bytes
//   rss_MB                            peak RSS of the process (getrusage ru_maxrss) so far
//   load1                             the 1-minute load average when the iteration ended
//
// BM_EmIterationHopper: the same iteration on the real Hopper pool (data/pools/hopper.h5,
// every 50-step segment once, features from the paper run's trained SPR encoder) with
// synthetic labels pointing into it: N users x 50 labels, each on a uniformly drawn pool
// segment, valued by one of three fixed random directions on the segment-mean features
// (user i in group i % 3), 10% skipped, 10% equal (0.5).
//   args: {users, mode}; mode 0 = reward_heads.aggregate none (minibatches of 256 labels),
//         1 = segments (minibatches of 256 distinct segments), 2 = segments at full batch
// Counters as above, plus wall_s (the shared machine's load shows here, not in cpu_s),
// labelled_segments (distinct segments with a weighted label), labels, steps_per_epoch
// (AdamW steps per member and epoch).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "data/pool.h"
#include "learning/leaky_em.h"
#include "learning/learning_test_config.h"
#include "learning/segment_aggregation.h"
#include "learning/spr.h"
#include "learning/spr_features.h"
#include "learning/synthetic_labels_test_support.h"
#include "nn/bench_peak.h"
#include "util/load_average.h"

namespace prec::learning {
namespace {

constexpr int kPoolSegments = 2000, kT = 50, kDim = 128, kK = 3, kLabels = 50;

using nn::bench::processCpuSeconds;

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// The 256^3 sgemm peak per CPU second, one BLAS thread: the best of five 0.1 s trials.
double peakCpuNow() {
  return nn::bench::sgemmPeak(1, 0.1, 5).cpu;
}

// The FLOP-bound counters of an iteration of `cpu` seconds and `flops` counted FLOPs, with the
// peak measured just before and just after it. An iteration takes minutes and the shared
// host's clock moves meanwhile, so the bound takes the higher peak (the stricter ratio).
void boundCounters(benchmark::State& state, double cpu, double flops, double peak_before,
                   double peak_after) {
  const double peak = std::max(peak_before, peak_after);
  state.counters["GFLOPS_cpu"] = flops / 1e9 / cpu;
  state.counters["peak_before_GFLOPS_cpu"] = peak_before;
  state.counters["peak_after_GFLOPS_cpu"] = peak_after;
  state.counters["peak_spread"] = std::abs(peak_before - peak_after) / peak;
  state.counters["ratio_to_bound"] = cpu / (flops / 1e9 / peak);
}

// The times of the benchmark's iterations of one EM round (E-step, hard assignment, leaky
// M-step of `epochs` epochs), each averaged over the iterations.
struct EmRoundTimes {
  double estep_cpu = 0, mstep_cpu = 0, wall = 0;
  double cpu() const { return estep_cpu + mstep_cpu; }
};

EmRoundTimes timeEmRounds(benchmark::State& state, const LabelledSegments& data, RewardHeads& heads,
                          std::vector<int>& z, const Eigen::VectorXd& log_rho, int epochs) {
  EmRoundTimes t;
  for (auto _ : state) {
    const auto w0 = std::chrono::steady_clock::now();
    const double t0 = processCpuSeconds();
    const Eigen::MatrixXd ll = heads.userLogLikelihood(data);  // E-step
    z = hardAssignment(ll, log_rho);
    const double t1 = processCpuSeconds();
    benchmark::DoNotOptimize(leakyMStep(data, heads, z, 0.05, epochs, 3));  // M-step
    t.estep_cpu += t1 - t0;
    t.mstep_cpu += processCpuSeconds() - t1;
    t.wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
  const double iters = double(state.iterations());
  t.estep_cpu /= iters;
  t.mstep_cpu /= iters;
  t.wall /= iters;
  return t;
}

// The labels of `pool` with one private cached segment each (a copy of the pool segment).
LabelledSegments distinctSegments(const LabelledSegments& pool) {
  LabelledSegments d;
  d.num_users = pool.num_users;
  d.segment_length = pool.segment_length;
  d.user = pool.user;
  d.value = pool.value;
  d.weight = pool.weight;
  const nn::Index t = pool.segment_length;
  d.features.resize(pool.featureDim(), nn::Index(pool.numLabels()) * t);
  for (int m = 0; m < pool.numLabels(); ++m) {
    d.features.middleCols(nn::Index(m) * t, t) = pool.features.middleCols(pool.segment[m] * t, t);
    d.segment.push_back(m);
  }
  return d;
}

void BM_EmIteration(benchmark::State& state) {
  SyntheticSpec spec;
  spec.users = static_cast<int>(state.range(0));
  spec.labels_per_user = kLabels;
  spec.groups = 3;
  spec.segments = kPoolSegments;
  spec.segment_length = kT;
  spec.feature_dim = kDim;
  const int epochs = static_cast<int>(state.range(1));
  const bool distinct = state.range(2) != 0;
  SyntheticSet s = makeSyntheticSet(spec);
  if (distinct) s.data = distinctSegments(s.data);
  const LabelledSegments& data = s.data;
  RewardHeads heads(paperRewardHeads(), kDim, kK, 1);
  std::vector<int> z(spec.users);
  for (int i = 0; i < spec.users; ++i) z[i] = i % kK;
  const Eigen::VectorXd log_rho = uniformLogPrior(kK);
  // Warm-up (untimed): one E-step touches the heads' workspaces (9 members x 12,800 columns)
  // once; a real EM pays that at its initialisation, not per iteration. It changes no weight.
  benchmark::DoNotOptimize(heads.userLogLikelihood(data).sum());
  const double peak_before = peakCpuNow();
  const EmRoundTimes t = timeEmRounds(state, data, heads, z, log_rho, epochs);
  const double cpu = t.cpu();
  const double transitions = double(spec.users) * kLabels * kT;
  const int members = kK * heads.ensembleSize();
  // Counted FLOPs (GEMMs only): training fwd+bwd on every labelled transition per head
  // member and epoch, plus the E-step's dropout-free forward over every cached segment.
  const double fwd = 2.0 * double(heads.head(0).member(0).macsPerSample());
  const double flops = members * (epochs * transitions * heads.trainFlopsPerStep() +
                                  double(data.numSegments()) * kT * fwd);
  state.counters["cpu_s"] = cpu;
  state.counters["estep_cpu_s"] = t.estep_cpu;
  state.counters["mstep_cpu_s"] = t.mstep_cpu;
  state.counters["us_per_transition"] = 1e6 * cpu / transitions;
  state.counters["GFLOP"] = flops / 1e9;
  boundCounters(state, cpu, flops, peak_before, peakCpuNow());
  state.counters["segments"] = data.numSegments();
  state.counters["cache_MB"] = double(data.features.size()) * sizeof(float) / 1e6;
  state.counters["rss_MB"] = peakRssMb();
  state.counters["load1"] = loadAverage1();
}
// Distinct (one segment per label) at the three N, then the pool-shaped cache at N = 300.
BENCHMARK(BM_EmIteration)
    ->Args({300, 3, 1})
    ->Args({1000, 3, 1})
    ->Args({3000, 3, 1})
    ->Args({300, 3, 0})
    ->Args({300, 1, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// The Hopper pool's segments once each, through the paper run's encoder (built on first use).
constexpr const char* kHopperPool = "/data/pools/hopper.h5";
constexpr const char* kHopperEncoder = "/results/runs/hopper_prec3_paper_s0/spr/encoder.bin";

const LabelledSegments* hopperSegments() {
  static std::unique_ptr<LabelledSegments> cached;
  if (cached) return cached.get();
  const std::string root = PREC_TEST_ROOT;
  if (!std::filesystem::exists(root + kHopperPool) ||
      !std::filesystem::exists(root + kHopperEncoder))
    return nullptr;
  const data::Pool pool = data::loadPool(root + kHopperPool);
  Encoder encoder = Encoder::load(root + kHopperEncoder);
  const SprTransitions tr = poolTransitions(pool);
  cached = std::make_unique<LabelledSegments>();
  cached->segment_length = pool.segment_length;
  cached->features =
      buildFeatureCache(encoder, tr.states, tr.actions, pool.segment_starts, pool.segment_length)
          .features;
  return cached.get();
}

constexpr std::uint64_t kHopperLabelSeed = 7;

// N users x kLabels synthetic labels on the pool's segments (see the header).
LabelledSegments hopperLabels(const LabelledSegments& segments, int users) {
  LabelledSegments d;
  d.num_users = users;
  d.segment_length = segments.segment_length;
  d.features = segments.features;
  const Eigen::MatrixXd mean = segmentMeanFeatures(segments);  // S x dim
  std::mt19937_64 rng(kHopperLabelSeed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd directions(mean.cols(), 3);
  for (Eigen::Index i = 0; i < directions.size(); ++i) directions.data()[i] = normal(rng);
  Eigen::MatrixXd score = mean * directions;  // S x 3
  score.rowwise() -= score.colwise().mean();
  std::uniform_int_distribution<int> pick(0, segments.numSegments() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int u = 0; u < users; ++u)
    for (int m = 0; m < kLabels; ++m) {
      const int seg = pick(rng);
      const double r = unit(rng);
      d.user.push_back(u);
      d.segment.push_back(seg);
      d.value.push_back(r < 0.1 ? 0.5f : (score(seg, u % 3) > 0 ? 1.0f : 0.0f));
      d.weight.push_back(r > 0.9 ? 0.0f : 1.0f);
    }
  return d;
}

void BM_EmIterationHopper(benchmark::State& state) {
  const LabelledSegments* pool = hopperSegments();
  if (!pool) {
    state.SkipWithError("needs data/pools/hopper.h5 and the paper run's SPR encoder");
    return;
  }
  const int users = static_cast<int>(state.range(0)), mode = static_cast<int>(state.range(1));
  const int workers = static_cast<int>(state.range(2));
  const int epochs = 3;
  const LabelledSegments data = hopperLabels(*pool, users);
  RewardHeadConfig hc = paperRewardHeads();
  hc.aggregate = mode == 0 ? SegmentAggregation::kNone : SegmentAggregation::kSegments;
  if (mode == 2) hc.batch = 0;
  hc.workers = workers;
  RewardHeads heads(hc, data.featureDim(), kK, 1);
  std::vector<int> z(users);
  for (int i = 0; i < users; ++i) z[i] = i % kK;
  const Eigen::VectorXd log_rho = uniformLogPrior(kK);
  benchmark::DoNotOptimize(heads.userLogLikelihood(data).sum());  // warm-up, as above
  const SegmentLabelSums sums = sumLabelsBySegment(data, Eigen::MatrixXd::Ones(users, 1));
  const int a = static_cast<int>(sums.segments.size());
  const int per_epoch = mode == 0 ? sums.labels : a;
  const int batch = hc.batch > 0 ? std::min(hc.batch, per_epoch) : per_epoch;
  const double peak_before = peakCpuNow();
  const EmRoundTimes t = timeEmRounds(state, data, heads, z, log_rho, epochs);
  const double cpu = t.cpu();
  const int members = kK * heads.ensembleSize();
  // Trained transitions per member and epoch: every weighted label's segment (mode 0) or every
  // labelled segment once (modes 1, 2); the E-step forward covers every pool segment.
  const double trained = double(per_epoch) * kT;
  const double fwd = 2.0 * double(heads.head(0).member(0).macsPerSample());
  const double flops = members * (epochs * trained * heads.trainFlopsPerStep() +
                                  double(data.numSegments()) * kT * fwd);
  state.counters["cpu_s"] = cpu;
  state.counters["wall_s"] = t.wall;
  state.counters["estep_cpu_s"] = t.estep_cpu;
  state.counters["mstep_cpu_s"] = t.mstep_cpu;
  state.counters["GFLOP"] = flops / 1e9;
  boundCounters(state, cpu, flops, peak_before, peakCpuNow());
  state.counters["labels"] = sums.labels;
  state.counters["labelled_segments"] = a;
  state.counters["steps_per_epoch"] = (per_epoch + batch - 1) / batch;
  state.counters["rss_MB"] = peakRssMb();
  state.counters["load1"] = loadAverage1();
}
// Args: users, mode, member threads. The per-label path at N = 300 only (it grows with the
// labels: about 20x longer at 3,000); the aggregated paths at the three N, on one thread and
// (N = 10,000) on the machine's two, as the learner runs it.
BENCHMARK(BM_EmIterationHopper)
    ->Args({300, 0, 1})
    ->Args({300, 1, 1})
    ->Args({3000, 1, 1})
    ->Args({10000, 1, 1})
    ->Args({10000, 1, 2})
    ->Args({300, 2, 1})
    ->Args({3000, 2, 1})
    ->Args({10000, 2, 1})
    ->Args({10000, 2, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace prec::learning

BENCHMARK_MAIN();
