#pragma once
// Makes the keyframes a robot shares from its EVO run (issue 13): after each
// Odometry::process, decide whether the frame is a keyframe (the body moved
// min_distance, turned min_rotation_deg, or the tracked features' median
// parallax since the last keyframe reached min_parallax_deg), and if so
// fill a Keyframe with the tracked features (bearings, inverse depths in
// this camera frame with their variances), a 32-byte ORB descriptor of each
// computed on the omnidirectional image at the tracked pixel, and the
// converged features as local map points.
// ORB's orientation: on a catadioptric image a yaw of the robot rotates the
// image about its centre, so each keypoint's angle is set to its radial
// direction (from the mirror centre) rather than ORB's intensity centroid;
// the descriptor is then invariant to the robot's heading by construction.
// A tracking loss restarts EVO's frame (a new segment, possibly another
// scale), so the producer starts a new session then: the merger treats it as
// a new unknown.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"
#include "aploop/fleet/keyframe.hpp"
#include "aploop/vo/odometry.hpp"

namespace aploop::fleet {

struct KeyframeProducerOptions {
  double min_distance = 0.25;      ///< [odometry units] travelled since the last keyframe.
  double min_rotation_deg = 20.0;  ///< Or turned.
  double min_parallax_deg = 4.0;   ///< Or median parallax of common tracks.
  int min_features = 30;           ///< Fewer features with a descriptor: no keyframe.
  /// Features with sigma(depth) / depth above this are sent without depth.
  double max_relative_depth_sigma = 0.3;
  int orb_patch_size = 31;  ///< ORB patch (and edge threshold) [px].
  [[nodiscard]] std::string validate(std::string_view owner = "keyframes") const;
};

class KeyframeProducer {
 public:
  KeyframeProducer(std::string robot, std::uint64_t first_session,
                   const camera::CameraModel& camera, const Eigen::Isometry3d& T_body_cam,
                   const KeyframeProducerOptions& options = {});
  ~KeyframeProducer();
  KeyframeProducer(const KeyframeProducer&) = delete;
  KeyframeProducer& operator=(const KeyframeProducer&) = delete;

  /// Call after every odometry.process(t, grey) with its result; returns the
  /// keyframe when this frame is one.
  std::optional<Keyframe> add(double t, const cv::Mat& grey, const vo::FrameResult& result,
                              const vo::Odometry& odometry);
  /// As above, with the odometry's tracked_features() taken after process()
  /// (a robot graph passes them from its evo node).
  std::optional<Keyframe> add(double t, const cv::Mat& grey, const vo::FrameResult& result,
                              const std::vector<vo::TrackedFeature>& tracked);
  [[nodiscard]] std::uint64_t session() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aploop::fleet
