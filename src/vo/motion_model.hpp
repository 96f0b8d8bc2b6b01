#pragma once
// Private to the vo module. The odometry's prediction of the next camera
// pose: the gyro rotation when given, else a constant-velocity model (the
// last camera motion, its translation scaled by the frame interval, at most
// 5x), else no motion.

#include <Eigen/Geometry>
#include <algorithm>
#include <optional>

namespace aploop::vo {

class MotionModel {
 public:
  explicit MotionModel(const Eigen::Isometry3d& T_body_cam)
      : T_body_cam_(T_body_cam), T_cam_body_(T_body_cam.inverse()) {}

  /// Forgets the velocity (a new segment starts at rest).
  void reset() { have_velocity_ = false; }

  /// Rotation camera_prev <- camera_cur expected for this frame; `gyro` is
  /// the body rotation body_prev <- body_cur.
  [[nodiscard]] Eigen::Matrix3d predicted_rotation(
      const std::optional<Eigen::Quaterniond>& gyro) const {
    if (gyro) return T_cam_body_.linear() * gyro->toRotationMatrix() * T_body_cam_.linear();
    if (have_velocity_) return last_step_.linear();
    return Eigen::Matrix3d::Identity();
  }

  /// T_world_cam predicted `dt` after `T_world_prev`.
  [[nodiscard]] Eigen::Isometry3d predict(const Eigen::Isometry3d& T_world_prev, double dt,
                                          const std::optional<Eigen::Quaterniond>& gyro) const {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = predicted_rotation(gyro);
    if (have_velocity_ && last_dt_ > 0) {
      step.translation() = last_step_.translation() * std::min(dt / last_dt_, 5.0);
    }
    return T_world_prev * step;
  }

  /// The camera moved by `step` (T_cprev_ccur) in `dt` seconds.
  void observe(const Eigen::Isometry3d& step, double dt) {
    last_step_ = step;
    last_dt_ = dt;
    have_velocity_ = true;
  }

 private:
  Eigen::Isometry3d T_body_cam_, T_cam_body_;
  Eigen::Isometry3d last_step_ = Eigen::Isometry3d::Identity();  ///< T_cprev_ccur.
  double last_dt_ = 0;
  bool have_velocity_ = false;
};

}  // namespace aploop::vo
