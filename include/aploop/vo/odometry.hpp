#pragma once
// EVO's visual front and middle end (issue 4, steps 1-7): one object per
// camera that takes frames and returns the camera-rig pose of each. It only
// composes the stages; each stage is its own class:
//   EPF denoising (optional) -> FeatureDetector (FAST, polar buckets) ->
//   FeatureTracker (pyramidal LK, forward-backward) -> bearings from the
//   camera model -> solve_two_view (start, after a loss) ->
//   solve_motion_depth (pose + inverse depths over the last L frames) ->
//   DepthFilter.
// Full pose update on every frame (the thesis's choice). Poses are of the
// body (IMU) frame in the VO world = the body frame at initialisation, in VO
// units (monocular: scale fixed at initialisation, see
// OdometryOptions::initial_median_depth).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"
#include "aploop/epf/options.hpp"
#include "aploop/vo/depth_filter.hpp"
#include "aploop/vo/feature_detector.hpp"
#include "aploop/vo/feature_tracker.hpp"
#include "aploop/vo/motion_depth.hpp"
#include "aploop/vo/point_cloud.hpp"
#include "aploop/vo/stage_timer.hpp"
#include "aploop/vo/two_view_init.hpp"
#include "aploop/vo/vo_motion.hpp"

namespace aploop::vo {

struct OdometryOptions {
  DetectorOptions detector;
  TrackerOptions tracker;
  TwoViewOptions init;
  MotionDepthOptions motion;
  DepthFilterOptions depth;
  int window = 5;  ///< L: frames in the sliding window.
  /// A feature joins the motion solve only when sigma(rho) / rho is below
  /// this: a depth triangulated from a tiny baseline (e.g. turning on the
  /// spot) would otherwise leave the translation's scale free.
  double max_depth_uncertainty = 0.3;
  int min_tracks = 25;  ///< Fewer solved features: tracking is lost.
  /// Give up an initialisation attempt (and restart from the current frame)
  /// after this many frames without enough parallax.
  int max_init_frames = 300;
  /// Monocular scale: VO units are chosen so that the median depth of the
  /// features at the first initialisation is this. After a loss the new
  /// segment keeps the last median depth, so the scale stays about continuous.
  double initial_median_depth = 1.0;
  /// A frame whose masked pixels have a standard deviation below this, or a
  /// mean below 8 / above 247 grey levels, is unusable (black, saturated).
  double min_frame_stddev = 4.0;
  int max_bad_frames = 10;  ///< Consecutive unusable frames before tracking is declared lost.
  bool denoise = false;     ///< EPF on every frame before detection.
  epf::Options epf;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "odometry") const;
};

enum class TrackingState { initialising, tracking };

/// What happened to one frame.
struct FrameResult {
  double t = 0;
  TrackingState state = TrackingState::initialising;
  bool pose_valid = false;  ///< `pose` holds a new estimate for this frame.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< World <- body.
  /// Body motion since the previous frame with a pose (for the EKF); empty on
  /// the first frame of a segment.
  std::optional<VoMotion> motion;
  /// This frame is the reference of a new initialisation (start, loss, or an
  /// attempt restarted): motions of the new segment are measured from here.
  /// pose_valid only for the very first frame (the origin) of a run.
  bool segment_start = false;
  /// At an initialisation: the poses of the frames between the segment's
  /// reference frame and this one, solved now that depths are known.
  std::vector<std::pair<double, Eigen::Isometry3d>> backfill;
  bool skipped = false;  ///< Frame not used (bad image or stamp).
  int tracked = 0;       ///< Features followed from the previous frame (LK survivors).
  int tracks = 0, solved = 0, new_features = 0;
  double rms_px = 0;
  std::string event;  ///< Human-readable, empty when nothing special happened.
};

/// A feature the odometry follows in the latest frame (for keyframe
/// producers such as the fleet's map sharing).
struct TrackedFeature {
  std::int32_t track_id = -1;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();     ///< Latest.
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitX();  ///< Latest, unit, camera frame.
  bool has_depth = false;                              ///< The depth filter has a measurement.
  bool converged = false;                              ///< sigma(rho) / rho below converged_ratio.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< VO world, from the anchor depth.
  double depth_sigma = 0;                              ///< Along the anchor ray, VO units.
};

struct OdometryCounters {
  std::size_t frames = 0, skipped_stamp = 0, skipped_image = 0;
  std::size_t initialisations = 0, losses = 0, failed_solves = 0;
};

class Odometry {
 public:
  Odometry(const camera::CameraModel& camera, const Eigen::Isometry3d& T_body_cam,
           const OdometryOptions& options);
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  /// Processes one 8-bit grey frame (the camera's size) taken at `t` [s].
  /// `gyro_rotation`, when given, is the body rotation since the previous
  /// call (body_prev <- body_cur, from the IMU); it predicts the features'
  /// motion for the tracker and the solver. Throws Error only for a frame of
  /// the wrong size or type; everything else is reported in the result.
  FrameResult process(double t, const cv::Mat& grey,
                      const std::optional<Eigen::Quaterniond>& gyro_rotation = std::nullopt);

  [[nodiscard]] const StageTimer& timer() const;
  [[nodiscard]] const OdometryCounters& counters() const;
  /// Converged features (still tracked and retired), in the VO world, grey
  /// from the anchor pixel; depth_sigma along the anchor ray, VO units.
  [[nodiscard]] PointCloud map_points() const;
  /// The features tracked in the latest frame, with their depth estimates.
  [[nodiscard]] std::vector<TrackedFeature> tracked_features() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aploop::vo
