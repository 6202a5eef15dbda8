#pragma once
// A callback queue that runs each callback at once, on the thread that delivers the message:
// the publisher's thread inside one nodelet manager, roscpp's network thread between
// processes. A subscriber on it answers with no thread hand-off at all, where a queue served
// by a thread of its own costs a wake-up per message (docs/world.md, "Lockstep").
//
// The delivering thread then runs the callback, so it suits short callbacks whose caller waits
// for the answer anyway (a policy's action for a sim in lockstep). It does not suit a callback
// that publishes back to a subscriber of the same thread's queue inline: that recursion would
// not end.
#include <ros/callback_queue_interface.h>

#include <atomic>
#include <cstdint>
#include <mutex>

namespace prec::ros_queue {

class InlineCallbackQueue : public ros::CallbackQueueInterface {
 public:
  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t /*owner_id*/) override {
    // One callback at a time, whichever thread delivers: the subscriber then never runs
    // concurrently with itself, so its subscription queue never answers TryAgain.
    std::lock_guard<std::mutex> lock(mutex_);
    if (disabled_) return;
    if (!callback->ready() || callback->call() != ros::CallbackInterface::Success) ++not_run_;
  }
  void removeByID(uint64_t /*owner_id*/) override {}

  // After disable() no callback runs (call before the subscriber's owner goes away).
  void disable() {
    std::lock_guard<std::mutex> lock(mutex_);
    disabled_ = true;
  }
  // Callbacks that were not ready or did not succeed (their message stays queued in roscpp's
  // subscription queue and goes with the next delivery).
  std::uint64_t notRun() const { return not_run_; }

 private:
  std::mutex mutex_;
  bool disabled_ = false;
  std::atomic<std::uint64_t> not_run_{0};
};

}  // namespace prec::ros_queue
