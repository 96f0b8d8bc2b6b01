#pragma once
// Private to the vo module. The live feature tracks of the odometry: follows
// them from frame to frame (LK with a predicted rotation), adds new ones where
// the detector finds room, and keeps the converged ones it retires for the
// map. It knows nothing of poses beyond the frame history it reads.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "aploop/camera/camera_model.hpp"
#include "aploop/vo/depth_filter.hpp"
#include "aploop/vo/feature_detector.hpp"
#include "aploop/vo/feature_tracker.hpp"
#include "aploop/vo/point_cloud.hpp"
#include "frame_history.hpp"

namespace aploop::vo {

struct Observation {
  int frame = 0;
  Eigen::Vector2d pixel;
};

struct Track {
  int id = 0;
  int anchor = 0;  ///< Frame index of the first observation.
  Eigen::Vector3d anchor_bearing;
  std::uint8_t grey = 0;
  std::vector<Observation> obs;  ///< After the anchor, pruned to the window.
  int seen = 1;                  ///< Frames tracked in, anchor included.
  DepthEstimate depth;
  Eigen::Vector2d pixel;    ///< Latest.
  Eigen::Vector3d bearing;  ///< Latest, unit, camera frame.
};

class TrackSet {
 public:
  TrackSet(const camera::CameraModel& camera, const FeatureDetector& detector,
           const FeatureTracker& tracker, const DepthFilter& depth_filter,
           const FrameHistory& history);

  [[nodiscard]] std::vector<Track>& tracks() { return tracks_; }
  [[nodiscard]] const std::vector<Track>& tracks() const { return tracks_; }
  [[nodiscard]] std::size_t size() const { return tracks_.size(); }

  /// Follows every track from the previous pyramid into `pyramid` (frame
  /// `frame`), starting LK where `R_prev_cur` (camera_prev <- camera_cur)
  /// moves its bearing; lost tracks are retired. Observations older than
  /// `oldest` are dropped when `prune` (tracking; during an initialisation
  /// all are kept). Without a previous image or tracks, all are retired.
  void track(const Pyramid& pyramid, const Eigen::Matrix3d& R_prev_cur, int frame, bool prune,
             int oldest);
  /// Remembers `pyramid` as the previous image of the next track().
  void set_previous(Pyramid pyramid) { previous_ = std::move(pyramid); }
  /// Forgets the previous image (a blackout): the next track() starts afresh.
  void forget_previous() { previous_ = {}; }

  /// Detects new features in `grey` (frame `frame`) away from the live ones,
  /// with the inverse depth guess `rho_guess`; returns how many were added.
  int add(const cv::Mat& grey, int frame, double rho_guess);

  /// Keeps the tracks whose `drop` flag is 0 (dropped ones are not retired:
  /// they are outliers).
  void remove(const std::vector<char>& drop);
  /// Replaces the tracks (an initialisation keeps its inliers).
  void replace(std::vector<Track> tracks) { tracks_ = std::move(tracks); }
  /// Retires every track.
  void clear();

  /// Converged features (retired and live), in the VO world.
  [[nodiscard]] PointCloud map_points() const;

 private:
  [[nodiscard]] CloudPoint cloud_point(const Track& t) const;
  void retire(const Track& t);

  const camera::CameraModel* camera_;
  const FeatureDetector* detector_;
  const FeatureTracker* tracker_;
  const DepthFilter* depth_filter_;
  const FrameHistory* history_;
  std::vector<Track> tracks_;
  Pyramid previous_;
  int next_id_ = 0;
  std::vector<CloudPoint> retired_;
};

}  // namespace aploop::vo
