#pragma once
// Pyramidal Lucas-Kanade tracking (Bouguet's implementation in OpenCV) with a
// forward-backward check (Kalal et al. 2010): a point is kept only if
// tracking it back from the new frame lands within fb_max_px of where it
// started, and it stays inside the camera's valid mask. Pyramids are built
// once per frame and reused as the "previous" frame next time.
//
// OpenCV's LK moves a patch by a translation only. When the camera rotates,
// patches of an omnidirectional image rotate with it (a yaw of the robot
// turns the whole cata image about its centre), and a translation-only model
// then follows a rotated patch with a bias or loses it. Given the local
// affine map of each patch (the rotation prior through the camera model),
// track() resamples the previous patch by it and runs a translation LK of
// the warped template (inverse compositional, Baker & Matthews 2004) so that
// LK only has to find the residual shift.

#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::vo {

struct TrackerOptions {
  int window_px = 11;       ///< LK window side.
  int levels = 2;           ///< Pyramid levels above the full image (motion is predicted).
  double fb_max_px = 0.75;  ///< Forward-backward error limit.
  /// Mean absolute grey difference between the matched patches (OpenCV's LK
  /// error) above which a match is dropped: catches LK settling on an
  /// unrelated patch, e.g. across a black or saturated frame.
  double max_patch_error = 25.0;
  int max_iterations = 10;
  double epsilon = 0.03;
  /// Patches are warped when some entry of (warp - identity) exceeds this
  /// (0.02: a 0.1 px displacement at the corner of an 11 px window); below
  /// it OpenCV's translation LK is as good and faster.
  double warp_min = 0.02;
  /// Warp patches by the predicted rotation (the odometry passes the maps);
  /// false: translation-only LK everywhere, the behaviour before issue 14.
  bool rotation_warp = true;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "tracker") const;
};

/// One frame's image pyramid.
struct Pyramid {
  std::vector<cv::Mat> levels;
  [[nodiscard]] bool empty() const { return levels.empty(); }
};

class FeatureTracker {
 public:
  FeatureTracker(const cv::Mat& mask, const TrackerOptions& options);

  [[nodiscard]] Pyramid build(const cv::Mat& grey) const;
  [[nodiscard]] const TrackerOptions& options() const { return options_; }

  /// Tracks `from` (pixels in `prev`) into `next`. `to` holds the initial
  /// guesses on input (e.g. from a rotation prior; same as `from` when
  /// unknown) and the tracked positions on output; returns 1 per kept point.
  /// `warps`, when given (one per point), are the predicted local maps
  /// d(next pixel) / d(prev pixel) around each point; patches whose map is
  /// far enough from the identity (warp_min) are tracked warped.
  std::vector<unsigned char> track(const Pyramid& prev, const Pyramid& next,
                                   const std::vector<cv::Point2f>& from,
                                   std::vector<cv::Point2f>& to,
                                   const std::vector<cv::Matx22f>* warps = nullptr) const;

 private:
  /// Warped pyramidal LK of one point from `a` into `b`: `p` in a, `q` the
  /// guess in b on input and the result on output; false when it fails.
  bool track_warped(const Pyramid& a, const Pyramid& b, const cv::Point2f& p,
                    const cv::Matx22f& warp, cv::Point2f& q, float& error) const;
  TrackerOptions options_;
  cv::Mat mask_;
};

}  // namespace aploop::vo
