#pragma once
// Pyramidal Lucas-Kanade tracking (Bouguet's implementation in OpenCV) with a
// forward-backward check (Kalal et al. 2010): a point is kept only if
// tracking it back from the new frame lands within fb_max_px of where it
// started, and it stays inside the camera's valid mask. Pyramids are built
// once per frame and reused as the "previous" frame next time.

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

  /// Tracks `from` (pixels in `prev`) into `next`. `to` holds the initial
  /// guesses on input (e.g. from a rotation prior; same as `from` when
  /// unknown) and the tracked positions on output; returns 1 per kept point.
  std::vector<unsigned char> track(const Pyramid& prev, const Pyramid& next,
                                   const std::vector<cv::Point2f>& from,
                                   std::vector<cv::Point2f>& to) const;

 private:
  TrackerOptions options_;
  cv::Mat mask_;
};

}  // namespace aploop::vo
