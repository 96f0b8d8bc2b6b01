#pragma once
// The end of a mission that lands: when the robot is down, the motors go
// off and the estimator is told (ControllerNode's `landed` output).
//
// Why: a quadrotor that keeps its motors on after touching the floor keeps
// chasing its estimate's last centimetres of error; it skids a few cm just
// above the floor, the floor stops it, the IMU feels that stop and the
// vision filter, which saw under 1 cm of the skid, then disagrees with EVO
// while the robot stands (seed 5 of the lockstep 10-seed flights: 10 gated
// motions, "EKF diverged", 1.45 s after a clean touch-down). Flight stacks
// disarm once landed (PX4's land detector, ArduPilot's) for that reason.
//
// Only a path that lands: it ends at or below its start's height (plus
// touchdown_height) after having been above that; a path that ends in the
// air (a hover test) never lands here (enabled() is false).
//
// Rule: the final descent is the path's tail that stays within
// `touchdown_height` of its end point's height (found once from the path).
// Landed, latched, at the first of
// - in the final descent, the estimated height within `touchdown_height` of
//   the end point's (a drop of at most that much when the motors stop), or
// - `settle_s` after the path's end (the descent is over whatever the
//   estimate says; an estimate that reads a few cm high must not keep the
//   motors on).

#include <optional>
#include <string>
#include <string_view>

#include "aploop/robot/quad_controller.hpp"
#include "aploop/sim/flight_trajectory.hpp"

namespace aploop::robot {

struct LandDetectorOptions {
  double touchdown_height = 0.05;  ///< [m] above the path's end point.
  double settle_s = 0.5;           ///< After the path's end [s].
  [[nodiscard]] std::string validate(std::string_view owner = "land_detector") const;
};

class LandDetector {
 public:
  LandDetector(const sim::FlightTrajectory& path, LandDetectorOptions options);
  /// Mission time `t` [s] (0 at the path's start) and the estimate; true
  /// once landed (latched).
  bool update(double t, const EstimatedState& estimate);
  [[nodiscard]] bool enabled() const { return enabled_; }
  [[nodiscard]] bool landed() const { return landed_at_.has_value(); }
  /// Mission time of the landing, if landed.
  [[nodiscard]] std::optional<double> landed_at() const { return landed_at_; }
  /// Mission time from which the path stays within touchdown_height of its end.
  [[nodiscard]] double final_descent_from() const { return descent_from_; }

 private:
  LandDetectorOptions options_;
  double end_z_, duration_, descent_from_;
  bool enabled_ = false;
  std::optional<double> landed_at_;
};

}  // namespace aploop::robot
