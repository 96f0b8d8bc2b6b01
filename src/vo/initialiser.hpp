#pragma once
// Private to the vo module. The monocular start of a VO segment: every track
// is anchored in a reference frame; once the bearings have enough parallax,
// the two-view solve (two_view_init.hpp) gives the relative pose and depths,
// scaled so that their median is the segment's target depth; the current
// frame and the frames in between are then solved with the depths held, and
// the inlier tracks keep their triangulated depths.

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "aploop/camera/camera_model.hpp"
#include "aploop/vo/depth_filter.hpp"
#include "aploop/vo/odometry.hpp"
#include "frame_history.hpp"
#include "track_set.hpp"

namespace aploop::vo {

struct Initialisation {
  enum class Status {
    waiting,      ///< Not enough parallax (or no solution) yet: try the next frame.
    restart,      ///< Too few tracks left or too many frames: start again here.
    initialised,  ///< Solved: tracking can start.
  };
  Status status = Status::waiting;
  int frames = 0;          ///< Frames since the reference.
  std::size_t tracks = 0;  ///< Live tracks when the attempt was made.
  /// initialised: the current camera pose, its covariance ([dt world; w right]), figures.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  int used_features = 0, inliers = 0;
  double rms_px = 0, parallax_deg = 0;
  /// The frames between the reference and the current one that were solved.
  std::vector<std::pair<int, Eigen::Isometry3d>> between;
};

class Initialiser {
 public:
  Initialiser(const camera::CameraModel& camera, const OdometryOptions& options,
              const DepthFilter& depth_filter)
      : camera_(&camera), options_(&options), depth_filter_(&depth_filter) {}

  /// Makes `frame`, at `T_world_ref`, the reference of the next attempts.
  void start(int frame, const Eigen::Isometry3d& T_world_ref) {
    reference_ = frame;
    T_world_ref_ = T_world_ref;
  }
  [[nodiscard]] int reference() const { return reference_; }
  [[nodiscard]] const Eigen::Isometry3d& T_world_ref() const { return T_world_ref_; }

  /// Tries to initialise at `frame`. When initialised, the solved poses are
  /// written into `history` and `tracks` keeps the inliers with their depths.
  Initialisation attempt(int frame, double median_depth, TrackSet& tracks, FrameHistory& history);

 private:
  const camera::CameraModel* camera_;
  const OdometryOptions* options_;
  const DepthFilter* depth_filter_;
  int reference_ = -1;
  Eigen::Isometry3d T_world_ref_ = Eigen::Isometry3d::Identity();
};

}  // namespace aploop::vo
