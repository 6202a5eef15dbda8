// parallelFor: every index exactly once, worker ids in range, the first failure rethrown
// after the other threads finished, and the caller's thread alone at one worker.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/parallel_for.h"

namespace prec {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceOnAtMostTheGivenThreads) {
  for (int workers : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(37);
    std::vector<int> worker_of(37, -1);
    parallelFor(37, workers, [&](int i, int w) {
      ++runs[i];
      worker_of[i] = w;
    });
    for (int i = 0; i < 37; ++i) {
      EXPECT_EQ(runs[i], 1) << "index " << i << ", workers " << workers;
      EXPECT_GE(worker_of[i], 0);
      EXPECT_LT(worker_of[i], workers);
    }
  }
  int calls = 0;
  parallelFor(0, 4, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, OneWorkerRunsInOrderOnTheCallersThread) {
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  parallelFor(5, 1, [&](int i, int w) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(w, 0);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ParallelFor, RethrowsTheFailureAfterEveryThreadFinished) {
  std::atomic<int> running{0};
  EXPECT_THROW(parallelFor(100, 2,
                           [&](int i, int) {
                             ++running;
                             if (i == 3) throw std::runtime_error("item 3");
                             --running;
                           }),
               std::runtime_error);
  // Only the failed item is still counted as running: no thread outlives the call.
  EXPECT_EQ(running, 1);
  // On one worker nothing after the failed index runs.
  int finished = 0;
  EXPECT_THROW(parallelFor(100, 1,
                           [&](int i, int) {
                             if (i == 3) throw std::runtime_error("item 3");
                             ++finished;
                           }),
               std::runtime_error);
  EXPECT_EQ(finished, 3);
}

}  // namespace
}  // namespace prec
