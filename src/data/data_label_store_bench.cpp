// Durable commit throughput of the label store alone (no ROS): one transaction per batch,
// WAL + synchronous=FULL, so every iteration pays one real fsync. labels/s is items_per_second.
#include <benchmark/benchmark.h>

#include "data/label_store.h"
#include "data/label_test_support.h"

namespace prec::data {
namespace {

void BM_LabelStoreCommit(benchmark::State& state) {
  testing::ScratchDir dir;
  LabelStore store(dir.file("bench.db"));
  const int batch = static_cast<int>(state.range(0));
  std::int64_t next = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<CollectedLabel> labels;
    labels.reserve(batch);
    for (int i = 0; i < batch; ++i, ++next) {
      labels.push_back(testing::validLabel(std::to_string(next), "user" + std::to_string(i % 30),
                                           std::to_string(i % 6)));
    }
    state.ResumeTiming();
    benchmark::DoNotOptimize(store.commit(labels));
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_LabelStoreCommit)
    ->Arg(1)
    ->Arg(100)
    ->Arg(1000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace prec::data

BENCHMARK_MAIN();
