#pragma once
// Private to the vo module. Gathers what run_vo returns: the VO and fused
// poses (an initialisation reports earlier frames late, so poses are kept by
// stamp, latest estimate wins), the events, and at the end the trajectories,
// the counters, the stage times and the point cloud moved into the output's
// frame.

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

#include "aploop/vo/odometry.hpp"
#include "aploop/vo/run.hpp"

namespace aploop::vo {

class Ekf;

class RunCollector {
 public:
  void add_event(double t, std::string text) { events_.push_back({t, std::move(text)}); }
  /// The odometry's result for the frame at `t` (its event, backfill, pose).
  void add_vo(double t, const FrameResult& r);
  /// The fused pose after the frame at `t`; `pose_valid`: the VO measured it.
  void add_fused(double t, const Eigen::Isometry3d& pose, bool pose_valid);

  /// Every VO pose collected so far re-expressed in the metric world:
  /// attitude R * R_vo, position scale * R * p_vo (the window's
  /// initialisation, which replaces the EKF's earlier estimates).
  void add_fused_from_vo(const Eigen::Matrix3d& R, double scale);
  /// The scale the point cloud and final_scale use instead of the EKF's.
  void set_scale(double scale) { scale_ = scale; }

  /// Fills `out` (whose `fused` flag is set) from the collected poses, the
  /// odometry and, when fused, the EKF.
  void finish(const Odometry& vo, const Ekf& ekf, RunResult& out);

 private:
  std::map<double, Eigen::Isometry3d> vo_poses_, fused_poses_;
  std::vector<RunEvent> events_;
  // Where the current VO segment sits in the EKF world (for the point cloud).
  std::optional<Eigen::Isometry3d> last_vo_pose_, last_fused_pose_;
  std::optional<double> scale_;
};

}  // namespace aploop::vo
