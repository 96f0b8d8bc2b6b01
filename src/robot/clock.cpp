#include "aploop/robot/clock.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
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
  // clock_nanosleep to the absolute time on CLOCK_MONOTONIC (libstdc++'s
  // steady_clock), in slices of at most kStopSlice so a stop is seen within
  // that; stop_requested() is one atomic load. Not a condition variable
  // waiting on the stop token: that registers a stop_callback on the
  // graph's one stop state at every sleep, and libstdc++ guards the state
  // with a spinlock that waits by sched_yield, which a SCHED_FIFO thread
  // spins on while the normal thread holding it is preempted (the rate
  // loop's late wake-ups; a livelock on 2 cores). No allocation either.
  constexpr double kStopSlice = 0.01;
  const double deadline = t + epoch_;
  for (;;) {
    if (stop.stop_requested()) return false;
    const double now = steady_seconds();
    if (now >= deadline) return true;
    const double until = std::min(deadline, now + kStopSlice);
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(std::floor(until));
    ts.tv_nsec = static_cast<long>((until - std::floor(until)) * 1e9);
    if (ts.tv_nsec >= 1000000000L) {
      ++ts.tv_sec;
      ts.tv_nsec -= 1000000000L;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);  // EINTR: looped
  }
}

double SimClock::now() const {
  std::lock_guard lock(mutex_);
  return now_;
}

bool SimClock::sleep_until(double t, std::stop_token stop) const {
  std::unique_lock lock(mutex_);
  if (now_ >= t) return !stop.stop_requested();
  std::condition_variable_any woken;
  const auto it = sleepers_.emplace(t, &woken);
  sleeper_came_.notify_all();
  woken.wait(lock, stop, [&] { return now_ >= t; });
  sleepers_.erase(it);
  return !stop.stop_requested();
}

std::size_t SimClock::asleep() const {
  return static_cast<std::size_t>(std::distance(sleepers_.upper_bound(now_), sleepers_.end()));
}

void SimClock::wake_due() const {
  for (auto it = sleepers_.begin(); it != sleepers_.end() && it->first <= now_; ++it)
    it->second->notify_one();
}

bool SimClock::advance_when_idle(std::size_t sleepers, std::stop_token stop,
                                 const std::function<bool()>& quiet) {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (!sleeper_came_.wait(lock, stop, [&] { return asleep() >= sleepers; })) return false;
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
    // A sleeper woken by the last advance may have been counted before it
    // left and may have left while quiet() was polled, before its next step
    // began: advancing now would jump to the next sleeper's time and skip its
    // periods (an IMU node that lost 45 of 50 steps in a 0.5 s lockstep
    // run). Advance only while they are all still asleep.
    if (asleep() >= sleepers) break;
  }
  if (const auto next = sleepers_.upper_bound(now_); next != sleepers_.end()) now_ = next->first;
  wake_due();
  return true;
}

void SimClock::advance_to(double t) {
  std::lock_guard lock(mutex_);
  require(std::isfinite(t) && t >= now_, [&] {
    return "simulated clock: cannot go from " + std::to_string(now_) + " s back to " +
           std::to_string(t) + " s";
  });
  now_ = t;
  wake_due();
}

}  // namespace aploop::robot
