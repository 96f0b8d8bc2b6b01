#pragma once
// The FlyPi's safe reaction to losing its pose fixes (EVO lost, camera
// gone): when the newest fix is older than `fix_timeout_s`, the mission is
// replaced by a landing where the robot is: level attitude at the heading of
// that moment, descending at `descent_speed` (QuadController::update_level).
// The position is not held: without fixes it is dead reckoning, and chasing
// its drift (a 0.005 rad/s gyro bias tilts the estimate, which then
// integrates g sin(tilt)) moves the robot further than not holding it. The
// IMU carries the attitude and the vertical speed for the seconds a landing
// takes. Once the robot must be down (the height at the loss over the
// descent speed, plus `halt_margin_s`) the motors stop: a vertical speed
// estimate that drifts would otherwise lift it off again. The landing is
// latched: fixes that come back do not resume the mission (a human
// decides that).
//
// Losing the IMU (imu_lost()) is worse: the estimate is then the
// controller's ImuLossObserver (motor model + vision poses). The reaction is
// to hover for `imu_loss_hover_s`, then land at `descent_speed`. While vision
// poses keep correcting the observer (`vision_fresh`) the position is
// observed, not dead-reckoned, so it is held: the robot brakes to where the
// IMU was lost and comes down there. Without them it is level flight as
// above (the vertical speed held at zero, then descending).

#include <optional>
#include <string>
#include <string_view>

#include "aploop/robot/quad_controller.hpp"

namespace aploop::robot {

struct FlightSupervisorOptions {
  double fix_timeout_s = 0.3;     ///< Age of the newest pose fix that starts a landing [s].
  double descent_speed = 0.5;     ///< [m/s]
  double halt_margin_s = 1.5;     ///< Time on the ground before the motors stop [s].
  double imu_loss_hover_s = 1.0;  ///< Hover after the IMU is lost, before landing [s].
  [[nodiscard]] std::string validate(std::string_view owner = "supervisor") const;
};

class FlightSupervisor {
 public:
  explicit FlightSupervisor(FlightSupervisorOptions options);
  /// The control for time `now`: the planned setpoint while fixes are
  /// fresh, else the landing.
  /// `vision_fresh`: after imu_lost(), vision poses still correct the
  /// estimate (hold the position; otherwise level flight).
  ControlOutput control(QuadController& controller, const PathSetpoint& planned,
                        const EstimatedState& estimate, double newest_fix_t, double now, double dt,
                        bool vision_fresh = false);
  /// The IMU is lost at `now` (`estimate`: the observer's): hover, then
  /// land. A landing under way goes on (its timing stays).
  void imu_lost(const EstimatedState& estimate, double now);
  [[nodiscard]] bool landing() const { return landing_start_.has_value(); }
  /// Landed and the motors are off (the control output is zero).
  [[nodiscard]] bool halted() const { return halted_; }
  /// When the landing started [s], if it did.
  [[nodiscard]] std::optional<double> landing_since() const { return landing_start_; }

 private:
  FlightSupervisorOptions options_;
  std::optional<double> landing_start_;
  void start_landing(const EstimatedState& estimate, double now, double hover_s);
  double yaw_ = 0.0, halt_at_ = 0.0, hover_until_ = 0.0;
  Eigen::Vector3d hold_ = Eigen::Vector3d::Zero();  ///< Where the landing started.
  bool imu_lost_ = false;
  bool halted_ = false;
};

}  // namespace aploop::robot
