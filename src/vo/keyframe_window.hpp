#pragma once
// Private to the vo module. The sliding window of the last keyframes
// (issue 14): per keyframe the navigation state (attitude, position,
// velocity, gyro and accelerometer biases, in a gravity-aligned metric
// world), the unit bearings of the features it saw, and the preintegrated
// IMU from the previous keyframe (Forster et al. 2017). Each feature has an
// inverse depth in its anchor keyframe (the first keyframe in the window
// that saw it). add() appends a keyframe and solves the window (Ceres,
// Levenberg-Marquardt, Schur on the depths) with the bearing residuals
// (bearing_factor.hpp), the IMU factors (imu_factor.hpp) and the prior from
// earlier marginalisations; beyond options.size keyframes the oldest is
// marginalised (marginalisation.hpp) together with the depths anchored in
// it. Ceres stays in the .cpp.
//
// A feature whose anchor is marginalised is re-anchored at the next
// keyframe that saw it and keeps its observations, which the prior holds as
// well (VINS-Mono's depth shift: counted twice), by default; starting it
// again instead (WindowOptions::reanchor_on_used_observations = false) is
// consistent but cuts the links between its observations before and after,
// and drifted twice as much on the urban canyon.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "aploop/vo/imu_preintegration.hpp"
#include "aploop/vo/imu_sample.hpp"
#include "aploop/vo/window_options.hpp"

namespace aploop::vo {

struct KeyframeObservation {
  std::int32_t track_id = -1;
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitX();  ///< unit, camera frame
  /// A guess of the feature's world position (metric), for its first depth.
  std::optional<Eigen::Vector3d> point_world;
};

struct WindowSolveStats {
  double solve_ms = 0, marginalise_ms = 0;  ///< wall time
  /// CPU time of the calling thread [ms] (what the work costs on a shared
  /// machine), split where the window spends it: building the problem (the
  /// residuals collected and handed to Ceres), Ceres's solve, the outlier
  /// check after it, and the marginalisation.
  WindowSolveProfile cpu;
  int keyframes = 0, features = 0, residuals = 0, iterations = 0, dropped = 0;
  double initial_cost = 0, final_cost = 0;
  bool converged = false;  ///< stopped by a tolerance, not the iteration cap
  int prior_rank = 0;      ///< rows of the marginalisation prior in the solve
  /// The keyframe marginalised after the solve, if any: its stamp and last state.
  std::optional<std::pair<double, NavState>> marginalised;
};

class KeyframeWindow {
 public:
  KeyframeWindow(const Eigen::Isometry3d& T_body_cam, const Eigen::Vector3d& gravity,
                 const WindowOptions& options);
  ~KeyframeWindow();
  KeyframeWindow(const KeyframeWindow&) = delete;
  KeyframeWindow& operator=(const KeyframeWindow&) = delete;

  /// Appends the keyframe at `t` with the state guess `guess`; the IMU
  /// between the previous keyframe and t is preintegrated from `imu` with
  /// the previous keyframe's bias estimates. The first keyframe gets the
  /// gauge and bias priors. Solves (when `solve`) and marginalises the
  /// oldest beyond options.size.
  WindowSolveStats add(double t, const NavState& guess,
                       const std::vector<KeyframeObservation>& observations,
                       std::span<const ImuSample> imu, bool solve = true);

  /// Solves the window again as it stands (no keyframe added, nothing
  /// marginalised): for tests and diagnosis.
  WindowSolveStats solve();

  /// The Gauss-Newton information of the window's problem at its current
  /// estimate (every residual, the priors included), over the keyframes'
  /// states [dphi (R Exp(dphi)), p, v, bg, ba], 15 per keyframe, oldest
  /// first, with the inverse depths eliminated (Schur complement). Its
  /// inverse is the states' covariance. For tests and diagnosis.
  [[nodiscard]] Eigen::MatrixXd information();

  [[nodiscard]] bool empty() const;
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] NavState latest() const;
  [[nodiscard]] double latest_t() const;
  [[nodiscard]] NavState state(std::size_t k) const;  ///< k = 0 oldest
  [[nodiscard]] double stamp(std::size_t k) const;
  [[nodiscard]] std::size_t marginalised() const;  ///< keyframes marginalised so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aploop::vo
