#pragma once
// FAST corners (Rosten & Drummond 2006, OpenCV) inside the camera's valid
// mask, spread over the image by bucketing. For a catadioptric camera the
// buckets are polar (rings x sectors of the mirror annulus), so corners cover
// every direction around the robot rather than crowding the textured parts;
// other cameras use a rectangular grid. Buckets that already hold enough live
// tracks get no new corners, so calling detect() every frame re-fills only
// where tracks were lost.

#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"

namespace aploop::vo {

struct DetectorOptions {
  int fast_threshold = 20;   ///< FAST intensity threshold (halved once if too few corners).
  int max_features = 200;    ///< Target number of live tracks.
  int rings = 3;             ///< Polar buckets: rings across the annulus ...
  int sectors = 16;          ///< ... times sectors around it.
  int min_distance_px = 10;  ///< No new corner closer than this to another feature.
  int border_px = 8;         ///< Distance kept from the mask's edge (LK window).
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "detector") const;
};

class FeatureDetector {
 public:
  FeatureDetector(const camera::CameraModel& camera, const DetectorOptions& options);

  /// New corners of `grey` (8-bit, the camera's size) in buckets that hold
  /// fewer than their share of `existing` points; strongest first per bucket.
  [[nodiscard]] std::vector<cv::Point2f> detect(const cv::Mat& grey,
                                                const std::vector<cv::Point2f>& existing) const;

  /// Bucket of a pixel, or -1 outside the mask.
  [[nodiscard]] int bucket_of(const cv::Point2f& p) const;
  [[nodiscard]] int bucket_count() const { return buckets_; }
  /// The mask corners are taken from (eroded camera mask).
  [[nodiscard]] const cv::Mat& mask() const { return mask_; }

 private:
  DetectorOptions options_;
  cv::Mat mask_;
  bool polar_ = false;
  double cx_ = 0, cy_ = 0, r_in_ = 0, r_out_ = 0;
  int width_ = 0, height_ = 0, grid_cols_ = 1, grid_rows_ = 1;
  int buckets_ = 1;
};

}  // namespace aploop::vo
