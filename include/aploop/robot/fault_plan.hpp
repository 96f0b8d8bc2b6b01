#pragma once
// Faults injected at given times of a run, from the command line
// (`aploop robot run --faults imu-nan@5s,camera-stop@8s`): the issue's "an
// IMU that starts returning NaN or stops", and a camera that stops. They are
// applied where the graph reads the device (the imu and camera nodes), so
// they work on any robot file, simulated or not, without editing it; the
// robot file's own keys (`imu_nan_after_s`, ... on the sim devices) remain.
//   imu-nan@T      every IMU sample stamped at or after T is NaN
//   imu-stop@T     no IMU sample stamped at or after T is delivered
//   camera-stop@T  no frame from T on (graph clock)
// T in seconds on the graph clock (the run starts at 0), an optional 's'.

#include <string>
#include <string_view>
#include <vector>

namespace aploop::robot {

enum class InjectedFaultKind { kImuNan, kImuStop, kCameraStop };

struct InjectedFault {
  InjectedFaultKind kind = InjectedFaultKind::kImuNan;
  double at_s = 0.0;  ///< Graph clock [s], finite, >= 0.
  bool operator==(const InjectedFault&) const = default;
};

/// In the order given; each kind at most once.
using FaultPlan = std::vector<InjectedFault>;

/// "imu-nan", "imu-stop", "camera-stop".
std::string_view fault_kind_name(InjectedFaultKind kind);
/// Parses "imu-nan@5s,camera-stop@8.5" ("none" or "" is no fault); throws
/// Error with one line naming the entry that is not KIND@SECONDS, an
/// unknown kind (with the known ones), a bad time or a kind given twice.
FaultPlan parse_fault_plan(std::string_view text);
/// "imu-nan@5s,camera-stop@8.5s" ("none" when empty); parses back equal.
std::string to_string(const FaultPlan& plan);
/// "imu-nan at 5 s".
std::string describe(const InjectedFault& fault);

}  // namespace aploop::robot
