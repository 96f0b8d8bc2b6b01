#include "aploop/robot/fault_plan.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"

namespace aploop::robot {
namespace {

constexpr std::array<std::pair<InjectedFaultKind, std::string_view>, 3> kFaultKinds{{
    {InjectedFaultKind::kImuNan, "imu-nan"},
    {InjectedFaultKind::kImuStop, "imu-stop"},
    {InjectedFaultKind::kCameraStop, "camera-stop"},
}};

constexpr std::string_view kKnownFaults = "imu-nan, imu-stop, camera-stop";

}  // namespace

std::string_view fault_kind_name(InjectedFaultKind kind) {
  for (const auto& [k, name] : kFaultKinds)
    if (k == kind) return name;
  return "?";
}

FaultPlan parse_fault_plan(std::string_view text) {
  FaultPlan plan;
  if (text.empty() || text == "none") return plan;
  for (const std::string_view field : split_fields(text, ',')) {
    const auto at = field.find('@');
    require(at != std::string_view::npos, [&] {
      return "--faults: '" + printable(field) +
             "' is not KIND@SECONDS (e.g. imu-nan@5s; kinds: " + std::string(kKnownFaults) + ")";
    });
    const std::string_view name = field.substr(0, at);
    std::string_view when = field.substr(at + 1);
    InjectedFault f;
    bool known = false;
    for (const auto& [k, n] : kFaultKinds)
      if (n == name) {
        f.kind = k;
        known = true;
      }
    require(known, [&] {
      return "--faults: unknown fault '" + printable(name) +
             "' (kinds: " + std::string(kKnownFaults) + ")";
    });
    if (!when.empty() && when.back() == 's') when.remove_suffix(1);
    double t = 0.0;
    const auto [end, ec] = std::from_chars(when.data(), when.data() + when.size(), t);
    require(!when.empty() && ec == std::errc() && end == when.data() + when.size() &&
                std::isfinite(t) && t >= 0.0,
            [&] {
              return "--faults: time of '" + printable(field) +
                     "' must be seconds >= 0 on the run's clock (e.g. 5s)";
            });
    f.at_s = t + 0.0;  // -0 reads as 0
    for (const InjectedFault& g : plan)
      require(g.kind != f.kind, [&] {
        return "--faults: '" + std::string(fault_kind_name(f.kind)) + "' is given twice";
      });
    plan.push_back(f);
  }
  return plan;
}

std::string to_string(const FaultPlan& plan) {
  if (plan.empty()) return "none";
  std::string out;
  for (const InjectedFault& f : plan) {
    if (!out.empty()) out += ",";
    out += std::string(fault_kind_name(f.kind)) + "@" + format_number(f.at_s) + "s";
  }
  return out;
}

std::string describe(const InjectedFault& fault) {
  return std::string(fault_kind_name(fault.kind)) + " at " + format_number(fault.at_s) + " s";
}

}  // namespace aploop::robot
