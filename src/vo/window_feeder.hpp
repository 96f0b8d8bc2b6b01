#pragma once
// Private to the vo module. Drives the keyframe window (keyframe_window.hpp)
// along a run, after the odometry has processed each frame:
//  - keyframe selection: the first tracked frame, then a frame whose median
//    rotation-compensated bearing change since the last keyframe exceeds
//    min_parallax_deg, or that keeps fewer than min_tracked_fraction of the
//    last keyframe's features (track loss), or max_interval_s after it;
//  - until the visual-inertial initialisation (vi_initialisation.hpp)
//    succeeds, keyframes are only collected (VO poses, up to scale); then
//    the last N of them start the window, metric and gravity-aligned, and
//    run_vo re-expresses every earlier pose with the found similarity;
//  - afterwards every keyframe is added to the window and solved; frames in
//    between get the latest keyframe's state composed with the VO motion
//    since that keyframe at the window's current scale (the per-frame cost
//    stays the odometry's).

#include <Eigen/Geometry>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aploop/vo/imu_sample.hpp"
#include "aploop/vo/odometry.hpp"
#include "aploop/vo/run.hpp"
#include "aploop/vo/vi_initialisation.hpp"
#include "keyframe_window.hpp"

namespace aploop::vo {

/// Whether the initialisation's last attempts agree: at least
/// o.init_agreement_attempts scales, all within o.init_agreement of the
/// newest (max - min). A run of attempts that keeps rising does not.
bool init_scales_agree(const std::deque<double>& scales, const WindowOptions& o);

struct WindowFrameOutput {
  std::optional<Eigen::Isometry3d> pose;  ///< metric world <- body
  /// Set on the frame the initialisation succeeded: world <- VO world as
  /// p_world = scale * R * p_vo, attitude R * R_vo.
  std::optional<std::pair<Eigen::Matrix3d, double>> vo_to_world;
  std::optional<double> solve_ms;      ///< when a keyframe was solved
  std::optional<double> solve_cpu_ms;  ///< ... its CPU time (this thread's clock)
  std::string event;
};

class WindowFeeder {
 public:
  /// `clean_imu`: the samples the EKF would accept (clean_imu()).
  WindowFeeder(std::vector<ImuSample> clean_imu, const Eigen::Isometry3d& T_body_cam,
               const RunOptions& options);

  WindowFrameOutput after_frame(const FrameResult& r, const Odometry& vo);

  [[nodiscard]] bool initialised() const { return window_ != nullptr; }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] const WindowCounters& counters() const { return counters_; }

 private:
  struct PendingKeyframe {
    double t = 0;
    Eigen::Isometry3d T_vo_body;
    std::vector<KeyframeObservation> observations;  ///< points in the VO world
  };

  [[nodiscard]] bool is_keyframe(const FrameResult& r,
                                 const std::vector<TrackedFeature>& now) const;
  bool try_initialise(WindowFrameOutput& out);
  void add_to_window(double t, const Eigen::Isometry3d& T_vo_body,
                     std::vector<KeyframeObservation> obs, WindowFrameOutput& out);
  void remember_keyframe(double t, const Eigen::Isometry3d& T_vo_body,
                         const std::vector<TrackedFeature>& now);
  void update_scale();
  void log_keyframe(const std::vector<KeyframeObservation>& obs, const WindowSolveStats& st);

  std::vector<ImuSample> imu_;
  Eigen::Isometry3d T_body_cam_;
  const RunOptions* options_;
  Eigen::Vector3d gravity_;
  std::unique_ptr<KeyframeWindow> window_;
  std::vector<PendingKeyframe> pending_;
  // The last keyframe: stamp, VO pose, its features' bearings.
  std::optional<double> last_kf_t_;
  Eigen::Isometry3d last_kf_vo_ = Eigen::Isometry3d::Identity();
  std::map<std::int32_t, Eigen::Vector3d> last_kf_bearings_;
  // The VO poses of the keyframes in the window (oldest first), for the scale.
  std::deque<std::pair<double, Eigen::Isometry3d>> window_vo_;
  Eigen::Matrix3d R_world_vo_ = Eigen::Matrix3d::Identity();
  double scale_ = 1.0;
  /// The scales of the last attempts that passed the gravity (and
  /// sensitivity) checks, at consecutive keyframes, oldest first.
  std::deque<double> init_scales_;
  WindowCounters counters_;
};

}  // namespace aploop::vo
