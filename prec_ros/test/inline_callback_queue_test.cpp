// InlineCallbackQueue: a callback runs inside addCallback, one at a time across threads, and
// not at all after disable(); a callback that is not ready or answers TryAgain is counted.
#include <gtest/gtest.h>
#include <prec_ros/inline_callback_queue.h>

#include <atomic>
#include <boost/make_shared.hpp>
#include <thread>
#include <vector>

namespace prec::ros_queue {
namespace {

class CountingCallback : public ros::CallbackInterface {
 public:
  explicit CountingCallback(CallResult result = Success, bool ready = true)
      : result_(result), ready_(ready) {}
  CallResult call() override {
    const int inside = ++inside_;
    if (inside > max_inside_) max_inside_ = inside;
    std::this_thread::yield();  // widen the window in which a second thread could enter
    ++calls_;
    --inside_;
    return result_;
  }
  bool ready() override { return ready_; }
  int calls() const { return calls_; }
  int maxInside() const { return max_inside_; }

 private:
  CallResult result_;
  bool ready_;
  std::atomic<int> calls_{0}, inside_{0}, max_inside_{0};
};

TEST(InlineCallbackQueue, RunsEachCallbackInsideAddCallback) {
  InlineCallbackQueue queue;
  auto cb = boost::make_shared<CountingCallback>();
  queue.addCallback(cb, 1);
  EXPECT_EQ(cb->calls(), 1);  // already run when addCallback returned
  queue.addCallback(cb, 1);
  EXPECT_EQ(cb->calls(), 2);
  EXPECT_EQ(queue.notRun(), 0u);
}

TEST(InlineCallbackQueue, CountsCallbacksThatAreNotReadyOrAskToBeTriedAgain) {
  InlineCallbackQueue queue;
  auto busy = boost::make_shared<CountingCallback>(ros::CallbackInterface::TryAgain);
  auto not_ready = boost::make_shared<CountingCallback>(ros::CallbackInterface::Success, false);
  queue.addCallback(busy, 1);
  queue.addCallback(not_ready, 2);
  EXPECT_EQ(busy->calls(), 1);
  EXPECT_EQ(not_ready->calls(), 0);
  EXPECT_EQ(queue.notRun(), 2u);
}

TEST(InlineCallbackQueue, RunsNothingAfterDisable) {
  InlineCallbackQueue queue;
  auto cb = boost::make_shared<CountingCallback>();
  queue.disable();
  queue.addCallback(cb, 1);
  EXPECT_EQ(cb->calls(), 0);
}

TEST(InlineCallbackQueue, NeverRunsTwoCallbacksAtOnceAcrossThreads) {
  InlineCallbackQueue queue;
  auto cb = boost::make_shared<CountingCallback>();
  constexpr int kThreads = 4, kEach = 2000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < kEach; ++i) queue.addCallback(cb, 1);
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(cb->calls(), kThreads * kEach);
  EXPECT_EQ(cb->maxInside(), 1);
}

}  // namespace
}  // namespace prec::ros_queue
