// libFuzzer target for the --faults list of `aploop robot run`
// ("imu-nan@5s,camera-stop@8s"): any text either parses into a plan of
// finite, non-negative times with each kind once, which prints back to text
// that parses to the same plan, or throws aploop::Error; nothing else is
// allowed.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/robot/fault_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const aploop::robot::FaultPlan plan = aploop::robot::parse_fault_plan(
        std::string_view(reinterpret_cast<const char*>(data), size));
    if (plan.size() > 3) __builtin_trap();  // three kinds, each at most once
    for (const auto& f : plan)
      if (!std::isfinite(f.at_s) || !(f.at_s >= 0) || std::signbit(f.at_s)) __builtin_trap();
    if (aploop::robot::parse_fault_plan(aploop::robot::to_string(plan)) != plan) __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
