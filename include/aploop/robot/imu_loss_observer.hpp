#pragma once
// The state estimate after the IMU is lost, from what is left: the rigid
// body driven by the controller's own commands (collective thrust and
// torques through the rotors' first-order lag, gravity, linear drag) and,
// when they come, vision poses (EVO's motions chained by the EKF node, or
// pose fixes) stamped with their exposure time. A pose corrects the state
// as a second-order observer per axis (attitude and body rate, position and
// velocity), at the exposure time: the error is taken against the predicted
// state of that moment (a short history), so the vision latency does not
// enter the loop, and the correction is applied to the present state.
//
// Why a model and not just the last pose: the rate loop needs a body rate
// at its 400 Hz, and vision gives attitude at 30 Hz, 30-60 ms late. With
// the model the commanded torque predicts the rate; vision removes the
// drift that model errors (rotor lag, battery, torque offsets) add. It is
// good for the seconds a hover and a landing take in simulation, where the
// model is the vehicle's; on a real airframe unmodelled torque offsets tilt
// it, which only vision can notice (see docs/robot.md).

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/robot/quad_controller.hpp"

namespace aploop::robot {

struct ImuLossObserverOptions {
  double mass = 0.6;                                ///< [kg] (the controller's)
  Eigen::Vector3d inertia{3.5e-3, 3.5e-3, 6.0e-3};  ///< [kg m^2] (the controller's)
  double motor_time_constant = 0.03;                ///< Rotor lag [s].
  double linear_drag = 0.15;                        ///< Body drag [N / (m/s)].
  /// Per vision pose: fraction of the attitude error removed, and the body
  /// rate correction per radian of error [1/s] (a 30 Hz second-order
  /// observer with a natural frequency of ~6 rad/s, damping ~0.8).
  double attitude_gain = 0.3, rate_gain = 1.2;
  /// The same for position and velocity (~3 rad/s).
  double position_gain = 0.15, velocity_gain = 0.3;
  double history_s = 0.5;  ///< How old a pose can be and still correct [s].
  [[nodiscard]] std::string validate(std::string_view owner = "imu_loss_observer") const;
};

class ImuLossObserver {
 public:
  explicit ImuLossObserver(ImuLossObserverOptions options);
  /// Starts from the last estimate made with the IMU, with `applied` the
  /// command in effect then (the rotors' state).
  void start(const EstimatedState& last, const ControlOutput& applied);
  [[nodiscard]] bool started() const { return started_; }
  /// Integrates to time t with `command` held since the previous call.
  void predict(const ControlOutput& command, double t);
  /// A vision pose T_world_body taken at time t (in the past); false when it
  /// is older than the history (not used).
  bool correct(double t, const Eigen::Isometry3d& T_world_body);
  /// The estimate at the last predict(), flagged as a normal state.
  [[nodiscard]] const EstimatedState& state() const { return x_; }
  [[nodiscard]] std::size_t corrections() const { return corrections_; }

 private:
  struct Past {
    double t;
    Eigen::Quaterniond q;
    Eigen::Vector3d p;
  };
  void remember();
  ImuLossObserverOptions options_;
  EstimatedState x_;
  double thrust_ = 0.0;  ///< Applied (lagged) collective thrust [N].
  Eigen::Vector3d torque_ = Eigen::Vector3d::Zero();
  std::vector<Past> history_;  ///< Ring buffer, allocated once.
  std::size_t head_ = 0, size_ = 0, corrections_ = 0;
  bool started_ = false;
};

}  // namespace aploop::robot
