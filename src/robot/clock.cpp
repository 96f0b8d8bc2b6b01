#include "aploop/robot/clock.hpp"

#include <time.h>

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

namespace {
thread_local int t_sleep_order = 0;
}  // namespace

struct SimClock::Sleeper {
  double t;
  int order;
  std::uint64_t arrival;
  bool woken = false;
  std::condition_variable_any cv;
  /// Due before `o`: earlier time, then lower thread order, then first come.
  [[nodiscard]] bool before(const Sleeper& o) const {
    if (t != o.t) return t < o.t;
    if (order != o.order) return order < o.order;
    return arrival < o.arrival;
  }
};

void SimClock::set_thread_order(int order) { t_sleep_order = order; }

void SimClock::set_lockstep(bool on) {
  std::lock_guard lock(mutex_);
  lockstep_ = on;
}

bool SimClock::sleep_until(double t, std::stop_token stop) const {
  std::unique_lock lock(mutex_);
  if (lockstep_ ? now_ > t : now_ >= t) return !stop.stop_requested();
  Sleeper me{t, t_sleep_order, arrivals_++, false, {}};
  sleepers_.push_back(&me);
  sleeper_came_.notify_all();
  me.cv.wait(lock, stop, [&] { return me.woken; });
  std::erase(sleepers_, &me);
  return !stop.stop_requested();
}

std::size_t SimClock::asleep() const {
  return static_cast<std::size_t>(std::count_if(sleepers_.begin(), sleepers_.end(),
                                                [](const Sleeper* s) { return !s->woken; }));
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
    // advance_to may have woken a sleeper while quiet() was polled; its step
    // has not begun, so wait for it to sleep again (waking the next one now
    // would jump past its periods).
    if (asleep() >= sleepers) break;
  }
  Sleeper* next = nullptr;
  for (Sleeper* s : sleepers_)
    if (!s->woken && (next == nullptr || s->before(*next))) next = s;
  if (next != nullptr) {
    now_ = std::max(now_, next->t);
    next->woken = true;
    next->cv.notify_one();
  }
  return true;
}

void SimClock::advance_to(double t) {
  std::lock_guard lock(mutex_);
  require(std::isfinite(t) && t >= now_, [&] {
    return "simulated clock: cannot go from " + std::to_string(now_) + " s back to " +
           std::to_string(t) + " s";
  });
  now_ = t;
  for (Sleeper* s : sleepers_) {
    if (!s->woken && s->t <= now_) {
      s->woken = true;
      s->cv.notify_one();
    }
  }
}

}  // namespace aploop::robot
