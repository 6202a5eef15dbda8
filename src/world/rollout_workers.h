#pragma once
// A small persistent thread pool for planner rollouts: run(count, fn) calls fn(i, worker)
// for every i in [0, count) across `threads` workers (the caller is worker 0) and returns
// when all are done. Workers live as long as the pool, so a planning step costs no thread
// start-up. Results must not depend on which worker ran an index (each worker owns its
// scratch mjData), which keeps planning deterministic.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace prec::world {

class RolloutWorkers {
 public:
  explicit RolloutWorkers(int threads);
  ~RolloutWorkers();
  RolloutWorkers(const RolloutWorkers&) = delete;
  RolloutWorkers& operator=(const RolloutWorkers&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  void run(int count, const std::function<void(int index, int worker)>& fn);

 private:
  void loop(int worker);
  void drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  int busy_ = 0;                  // workers still inside the current job
  unsigned long generation_ = 0;  // bumps once per run() so workers see each job once
  bool stop_ = false;
};

}  // namespace prec::world
