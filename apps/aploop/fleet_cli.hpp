#pragma once
// What the fleet's commands (topic, record, play) share: Ctrl-C as a flag the
// loops poll, ROS wall time, and the QoS of tools that listen to any writer.
#include <chrono>
#include <csignal>

#include "aploop/fleet/messages.hpp"
#include "aploop/fleet/qos.hpp"

namespace aploop::cli {

// SIGINT only sets a flag; the loops poll it at least every 100 ms.
inline volatile std::sig_atomic_t g_interrupted = 0;
extern "C" inline void on_fleet_sigint(int) { g_interrupted = 1; }

class SigintScope {
 public:
  SigintScope() : previous_(std::signal(SIGINT, on_fleet_sigint)) { g_interrupted = 0; }
  ~SigintScope() { std::signal(SIGINT, previous_); }
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  void (*previous_)(int);
};

// Seconds on the steady clock since `start`: the tools' loops run for a
// --duration and report progress once a second.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ROS time as rclcpp's system clock gives it: seconds and nanoseconds since 1970.
inline fleet::msg::Time wall_time() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
}

// Listening tools default to best-effort, which DDS matches with every
// writer (a reliable reader would not see best-effort sensor topics), with a
// history long enough not to drop a burst between two polls.
inline fleet::Qos listener_qos(const std::string& profile) {
  if (!profile.empty()) return fleet::Qos::profile(profile);
  fleet::Qos q = fleet::Qos::sensor_data();
  q.depth = 100;
  return q;
}

}  // namespace aploop::cli
