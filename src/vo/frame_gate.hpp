#pragma once
// Private to the vo module. Decides whether a frame is used: its stamp must
// follow the last used one and its image must show something (not black,
// saturated or featureless). Skipped frames' gyro rotations are carried to
// the next used frame; a run of unusable frames longer than max_bad_frames
// is a blackout, after which tracking restarts.

#include <Eigen/Geometry>
#include <limits>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "aploop/vo/odometry.hpp"

namespace aploop::vo {

struct Admission {
  bool usable = false;
  /// The body rotation since the last used frame (skipped frames included);
  /// empty when a frame on the way came without one.
  std::optional<Eigen::Quaterniond> gyro;
  bool long_gap = false;  ///< Usable after more than max_bad_frames unusable ones.
  int bad_frames = 0;     ///< Unusable frames in a row, this one included (when unusable).
  bool blackout = false;  ///< This unusable frame is the (max_bad_frames + 1)-th in a row.
};

class FrameGate {
 public:
  FrameGate(const OdometryOptions& options, const cv::Mat& mask)
      : options_(&options), mask_(mask) {}

  /// The stamp is finite and after the last used frame's.
  [[nodiscard]] bool stamp_ok(double t) const { return t > last_t_ && std::isfinite(t); }

  /// Judges the image of a frame whose stamp is ok; `gyro` is the body
  /// rotation since the previous call.
  Admission admit(double t, const cv::Mat& grey, const std::optional<Eigen::Quaterniond>& gyro);

 private:
  [[nodiscard]] bool usable(const cv::Mat& grey) const;

  const OdometryOptions* options_;
  cv::Mat mask_;
  double last_t_ = -std::numeric_limits<double>::infinity();
  int bad_frames_ = 0;
  Eigen::Quaterniond pending_gyro_ = Eigen::Quaterniond::Identity();
  bool pending_gyro_valid_ = true;
};

}  // namespace aploop::vo
