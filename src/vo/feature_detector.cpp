#include "aploop/vo/feature_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string DetectorOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("fast_threshold", fast_threshold, 1, 254)
      .positive("max_features", max_features)
      .positive("rings", rings)
      .positive("sectors", sectors)
      .positive("min_distance_px", min_distance_px)
      .non_negative("border_px", border_px);
  return v.message();
}

FeatureDetector::FeatureDetector(const camera::CameraModel& camera, const DetectorOptions& options)
    : options_(options), width_(camera.width()), height_(camera.height()) {
  require_valid(options.validate());
  mask_ = camera.mask();
  if (options.border_px > 0) {
    const int k = 2 * options.border_px + 1;
    cv::erode(mask_, mask_, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  }
  if (const auto& a = camera.annulus()) {
    polar_ = true;
    cx_ = a->centre.x();
    cy_ = a->centre.y();
    r_in_ = a->inner_radius + options.border_px;
    r_out_ = std::min(a->outer_radius - options.border_px,
                      std::hypot(std::max(cx_, width_ - cx_), std::max(cy_, height_ - cy_)));
    buckets_ = options.rings * options.sectors;
  } else {
    // About square cells with rings x sectors buckets in total.
    const double aspect = static_cast<double>(width_) / height_;
    const double n = options.rings * options.sectors;
    grid_cols_ = std::max(1, static_cast<int>(std::round(std::sqrt(n * aspect))));
    grid_rows_ = std::max(1, static_cast<int>(std::round(n / grid_cols_)));
    buckets_ = grid_cols_ * grid_rows_;
  }
}

int FeatureDetector::bucket_of(const cv::Point2f& p) const {
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || mask_.at<unsigned char>(y, x) == 0) {
    return -1;
  }
  if (polar_) {
    const double dx = p.x - cx_, dy = p.y - cy_;
    const double r = std::hypot(dx, dy);
    const int ring =
        std::clamp(static_cast<int>((r - r_in_) / std::max(r_out_ - r_in_, 1.0) * options_.rings),
                   0, options_.rings - 1);
    const double angle = std::atan2(dy, dx) + std::numbers::pi;
    const int sector =
        std::clamp(static_cast<int>(angle / (2 * std::numbers::pi) * options_.sectors), 0,
                   options_.sectors - 1);
    return ring * options_.sectors + sector;
  }
  const int col = std::clamp(x * grid_cols_ / width_, 0, grid_cols_ - 1);
  const int row = std::clamp(y * grid_rows_ / height_, 0, grid_rows_ - 1);
  return row * grid_cols_ + col;
}

std::vector<cv::Point2f> FeatureDetector::detect(const cv::Mat& grey,
                                                 const std::vector<cv::Point2f>& existing) const {
  require(grey.type() == CV_8UC1 && grey.cols == width_ && grey.rows == height_,
          "feature detector: expected an 8-bit " + std::to_string(width_) + "x" +
              std::to_string(height_) + " grey image");
  const int per_bucket = std::max(1, (options_.max_features + buckets_ - 1) / buckets_);
  std::vector<int> fill(buckets_, 0);
  // Occupancy grid with cells of min_distance: a cheap "no corner nearby" test.
  const int cell = options_.min_distance_px;
  const int gw = width_ / cell + 1, gh = height_ / cell + 1;
  std::vector<unsigned char> occupied(static_cast<std::size_t>(gw) * gh, 0);
  const auto occ = [&](int x, int y) -> unsigned char& {
    return occupied[static_cast<std::size_t>(y) * gw + x];
  };
  const auto near_occupied = [&](const cv::Point2f& p) {
    const int gx = static_cast<int>(p.x) / cell, gy = static_cast<int>(p.y) / cell;
    for (int y = std::max(0, gy - 1); y <= std::min(gh - 1, gy + 1); ++y) {
      for (int x = std::max(0, gx - 1); x <= std::min(gw - 1, gx + 1); ++x) {
        if (occ(x, y)) return true;
      }
    }
    return false;
  };
  for (const auto& p : existing) {
    const int b = bucket_of(p);
    if (b >= 0) ++fill[b];
    const int gx = static_cast<int>(p.x) / cell, gy = static_cast<int>(p.y) / cell;
    if (gx >= 0 && gy >= 0 && gx < gw && gy < gh) occ(gx, gy) = 1;
  }
  if (static_cast<int>(existing.size()) >= options_.max_features) return {};

  std::vector<cv::KeyPoint> corners;
  cv::FAST(grey, corners, options_.fast_threshold, true);
  if (static_cast<int>(corners.size()) < options_.max_features) {
    // Low-contrast frame: one more pass at half the threshold.
    corners.clear();
    cv::FAST(grey, corners, std::max(1, options_.fast_threshold / 2), true);
  }
  std::sort(corners.begin(), corners.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  std::vector<cv::Point2f> fresh;
  for (const auto& kp : corners) {
    const int b = bucket_of(kp.pt);
    if (b < 0 || fill[b] >= per_bucket || near_occupied(kp.pt)) continue;
    ++fill[b];
    occ(static_cast<int>(kp.pt.x) / cell, static_cast<int>(kp.pt.y) / cell) = 1;
    fresh.push_back(kp.pt);
  }
  return fresh;
}

}  // namespace aploop::vo
