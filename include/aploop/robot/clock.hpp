#pragma once
// One time base for the whole robot: every node reads time and sleeps through
// a Clock, so the same graph runs on the steady clock on hardware and on a
// simulated clock in tests and simulation (where deadline tests must not
// depend on how loaded the machine is).

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stop_token>
#include <vector>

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
  /// threads are blocked in sleep_until, then wakes the one due first,
  /// advancing the time to its wake time. Sleepers due at the same time are
  /// woken one per call, in the order of set_thread_order (then of arrival),
  /// so with every periodic thread counted and `quiet` = Graph::idle the
  /// events of one instant happen one after the other, in the same order
  /// every run: what happens does not depend on the machine's speed or load.
  /// `quiet`, when given, must also hold before a sleeper is woken (polled:
  /// Graph::idle, for the threads that wait on their inputs, not the clock).
  /// Returns false on a stop.
  bool advance_when_idle(std::size_t sleepers, std::stop_token stop,
                         const std::function<bool()>& quiet = {});
  /// The calling thread's rank among sleepers due at the same time (lower
  /// first; default 0). The graph gives each node's thread its node's index.
  static void set_thread_order(int order);
  /// For a lockstep driver: sleep_until(now()) then waits for its turn
  /// like any other instant (without it, the nodes' first steps at the
  /// start returned at once and ran together).
  void set_lockstep(bool on);

 private:
  struct Sleeper;
  /// Sleepers not yet woken.
  [[nodiscard]] std::size_t asleep() const;

  mutable std::mutex mutex_;
  /// Told when a thread starts sleeping (the lockstep driver counts them).
  mutable std::condition_variable_any sleeper_came_;
  double now_;
  /// The threads in sleep_until, each with its own condition variable, so
  /// a wake-up wakes only the thread it is for (one shared one woke every
  /// node thread at every 1 ms step: most of a lockstep run's context
  /// switches).
  mutable std::vector<Sleeper*> sleepers_;
  mutable std::uint64_t arrivals_ = 0;
  bool lockstep_ = false;
};

}  // namespace aploop::robot
