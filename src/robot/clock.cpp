#include "aploop/robot/clock.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "aploop/core/error.hpp"

namespace aploop::robot {
namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

SteadyClock::SteadyClock() : epoch_(steady_seconds()) {}

void SteadyClock::restart() { epoch_ = steady_seconds(); }

double SteadyClock::now() const { return steady_seconds() - epoch_; }

bool SteadyClock::sleep_until(double t, std::stop_token stop) const {
  // A private condition variable that is never notified: the wait ends at
  // the deadline or through the stop token's callback. One per thread, made
  // once: libstdc++'s condition_variable_any allocates its internal mutex in
  // its constructor, which every period of the 400 Hz rate loop would do.
  thread_local std::mutex mutex;
  thread_local std::condition_variable_any cv;
  std::unique_lock lock(mutex);
  const auto deadline = std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(t + epoch_)));
  cv.wait_until(lock, stop, deadline, [] { return false; });
  return !stop.stop_requested();
}

double SimClock::now() const {
  std::lock_guard lock(mutex_);
  return now_;
}

bool SimClock::sleep_until(double t, std::stop_token stop) const {
  std::unique_lock lock(mutex_);
  if (now_ >= t) return !stop.stop_requested();
  const auto it = wake_times_.insert(t);
  changed_.notify_all();  // a lockstep driver counts sleepers
  changed_.wait(lock, stop, [&] { return now_ >= t; });
  wake_times_.erase(it);
  return !stop.stop_requested();
}

bool SimClock::advance_when_idle(std::size_t sleepers, std::stop_token stop,
                                 const std::function<bool()>& quiet) {
  {
    std::unique_lock lock(mutex_);
    for (;;) {
      if (!changed_.wait(lock, stop, [&] { return wake_times_.size() >= sleepers; })) return false;
      if (!quiet) break;
      lock.unlock();
      // Polled: a few yields, then short sleeps, so the driver does not take
      // the core from the nodes it waits for (2 cores, a loaded machine).
      for (int k = 0; !quiet(); ++k) {
        if (stop.stop_requested()) return false;
        if (k < 8)
          std::this_thread::yield();
        else
          std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
      lock.lock();
      // A sleeper woken by the last advance may still have been counted (its
      // wake time is erased only when it holds the lock again) and may have
      // left while quiet() was polled, before its next step began: advancing
      // now would jump to the next sleeper's time and skip its periods (an
      // IMU node that lost 45 of 50 steps in a 0.5 s lockstep run). Advance
      // only while they are all still asleep.
      if (wake_times_.size() >= sleepers) break;
    }
    now_ = std::max(now_, *wake_times_.begin());
  }
  changed_.notify_all();
  return true;
}

void SimClock::advance_to(double t) {
  {
    std::lock_guard lock(mutex_);
    require(std::isfinite(t) && t >= now_, [&] {
      return "simulated clock: cannot go from " + std::to_string(now_) + " s back to " +
             std::to_string(t) + " s";
    });
    now_ = t;
  }
  changed_.notify_all();
}

}  // namespace aploop::robot
