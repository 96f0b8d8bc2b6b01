#pragma once
// The doorbell of a node's executor thread: input edges ring it on every
// push, the thread waits on it when it has nothing to do, and stop() ends
// the wait for good. Not a condition_variable_any waiting on a stop_token:
// that registers a stop_callback on the graph's one stop state at every
// wait, and libstdc++ guards that state with a spinlock that waits by
// sched_yield. A normal thread preempted while holding it leaves every
// SCHED_FIFO thread that wants it spinning (yield gives the CPU to no
// lower priority): the rate loop's misses, and on 2 cores a livelock until
// the kernel's real-time throttling let the holder run. The graph
// registers one stop callback per executor (which calls stop()) instead.

#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace aploop::robot {

class Wakeup {
 public:
  void notify() {
    {
      std::lock_guard lock(mutex_);
      ++rings_;
    }
    cv_.notify_one();
  }
  /// Ends every wait, now and later.
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopped_ = true;
    }
    cv_.notify_all();
  }
  /// Waits until a ring newer than the last wait's or a stop; returns false on stop.
  bool wait() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return rings_ != seen_ || stopped_; });
    seen_ = rings_;
    return !stopped_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t rings_ = 0, seen_ = 0;
  bool stopped_ = false;
};

}  // namespace aploop::robot
