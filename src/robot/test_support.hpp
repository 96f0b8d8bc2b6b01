#pragma once
// Test helpers of the robot module: a bounded wait, so a graph that does not
// stop fails the test instead of hanging the suite.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <future>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

#include "aploop/core/error.hpp"
#include "aploop/robot/clock.hpp"

namespace aploop::robot::testing {

/// Runs `f` on a thread and returns its result; if it has not returned after
/// `limit`, the process ends with a message (a hung thread cannot be joined
/// and a test that hangs tells nobody anything).
template <class F>
auto within(std::chrono::seconds limit, std::string_view what, F&& f) {
  auto future = std::async(std::launch::async, std::forward<F>(f));
  if (future.wait_for(limit) != std::future_status::ready) {
    std::fprintf(stderr, "FATAL: %.*s did not return within %lld s (a hang)\n",
                 static_cast<int>(what.size()), what.data(), static_cast<long long>(limit.count()));
    std::_Exit(3);
  }
  return future.get();
}

/// The message of the aploop::Error that `f` throws ("" when none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

/// Drives a SimClock in lockstep on its own thread (SimClock::advance_when_idle
/// with `sleepers`, and `quiet` when given: Graph::idle) until destroyed.
class Lockstep {
 public:
  Lockstep(SimClock& clock, std::size_t sleepers, std::function<bool()> quiet = {})
      : thread_([&clock, sleepers, quiet = std::move(quiet)](std::stop_token stop) {
          while (clock.advance_when_idle(sleepers, stop, quiet)) {
          }
        }) {}

 private:
  std::jthread thread_;
};

}  // namespace aploop::robot::testing
