#pragma once
// One time base for the whole robot: every node reads time and sleeps through
// a Clock, so the same graph runs on the steady clock on hardware and on a
// simulated clock in tests and simulation (where deadline tests must not
// depend on how loaded the machine is).

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <stop_token>

namespace aploop::robot {

/// Seconds since the clock's epoch (steady: since construction; simulated:
/// whatever the simulation set).
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual double now() const = 0;
  /// Blocks until now() >= t or a stop is requested on `stop`; returns false
  /// when it returned because of the stop.
  virtual bool sleep_until(double t, std::stop_token stop) const = 0;
};

/// std::chrono::steady_clock: monotonic, never jumps (NTP or the user
/// setting the date must not turn into a deadline miss).
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  /// Time 0 is now. Only while no thread reads the clock: the CLI calls it
  /// after building the robot, so a run's time starts at 0 like the
  /// simulated flight it follows.
  void restart();
  [[nodiscard]] double now() const override;
  bool sleep_until(double t, std::stop_token stop) const override;

 private:
  double epoch_;  ///< steady_clock seconds at construction
};

/// Time that moves only when the owner calls advance_to / advance_by: a test
/// or a simulation decides what a step "costs", so deadline counts are exact.
class SimClock final : public Clock {
 public:
  explicit SimClock(double start = 0.0) : now_(start) {}
  [[nodiscard]] double now() const override;
  bool sleep_until(double t, std::stop_token stop) const override;
  /// Sets the time (throws Error when t is earlier than now: time never runs
  /// backwards) and wakes every sleeper whose time has come.
  void advance_to(double t);
  void advance_by(double dt) { advance_to(now() + dt); }
  /// Lockstep driving (discrete-event style): waits until at least `sleepers`
  /// threads are blocked in sleep_until, then advances to the earliest time
  /// one of them waits for. Returns false on a stop. With every periodic
  /// thread counted, time moves only while all of them are idle, so what
  /// happens in a step does not depend on the machine's speed.
  /// `quiet`, when given, must also hold before the time moves (polled:
  /// Graph::idle, for the threads that wait on their inputs, not the clock).
  bool advance_when_idle(std::size_t sleepers, std::stop_token stop,
                         const std::function<bool()>& quiet = {});

 private:
  /// Threads in sleep_until whose time has not come (a woken one leaves
  /// its entry until it holds the lock again, so it is not counted).
  [[nodiscard]] std::size_t asleep() const;
  /// Notifies the sleepers whose time has come (with mutex_ held).
  void wake_due() const;

  mutable std::mutex mutex_;
  /// Told when a thread starts sleeping (the lockstep driver counts them).
  mutable std::condition_variable_any sleeper_came_;
  double now_;
  /// The threads in sleep_until: wake time and each one's own condition
  /// variable, so an advance wakes only those whose time has come (one
  /// shared one woke every node thread at every 1 ms step: most of a
  /// lockstep run's context switches).
  mutable std::multimap<double, std::condition_variable_any*> sleepers_;
};

}  // namespace aploop::robot
