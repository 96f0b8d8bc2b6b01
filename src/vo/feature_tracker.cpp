#include "aploop/vo/feature_tracker.hpp"

#include <cmath>
#include <opencv2/video/tracking.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string TrackerOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(window_px >= 5 && window_px % 2 == 1, "window_px", window_px, "odd and >= 5")
      .in_range("levels", levels, 0, 6)
      .positive("fb_max_px", fb_max_px)
      .positive("max_patch_error", max_patch_error)
      .positive("max_iterations", max_iterations)
      .positive("epsilon", epsilon);
  return v.message();
}

FeatureTracker::FeatureTracker(const cv::Mat& mask, const TrackerOptions& options)
    : options_(options), mask_(mask) {
  require_valid(options.validate());
}

Pyramid FeatureTracker::build(const cv::Mat& grey) const {
  Pyramid p;
  cv::buildOpticalFlowPyramid(grey, p.levels, {options_.window_px, options_.window_px},
                              options_.levels, true);
  return p;
}

std::vector<unsigned char> FeatureTracker::track(const Pyramid& prev, const Pyramid& next,
                                                 const std::vector<cv::Point2f>& from,
                                                 std::vector<cv::Point2f>& to) const {
  std::vector<unsigned char> keep(from.size(), 0);
  if (from.empty()) return keep;
  require(to.size() == from.size(), "feature tracker: initial guesses do not match the points");
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                  options_.max_iterations, options_.epsilon);
  const cv::Size win(options_.window_px, options_.window_px);
  std::vector<unsigned char> status, back_status;
  std::vector<float> forward_error, error;
  cv::calcOpticalFlowPyrLK(prev.levels, next.levels, from, to, status, forward_error, win,
                           options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> back = from;
  cv::calcOpticalFlowPyrLK(next.levels, prev.levels, to, back, back_status, error, win,
                           options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  const double fb2 = options_.fb_max_px * options_.fb_max_px;
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (!status[i] || !back_status[i] || forward_error[i] > options_.max_patch_error) continue;
    const cv::Point2f d = back[i] - from[i];
    if (d.dot(d) > fb2) continue;
    const int x = static_cast<int>(std::lround(to[i].x));
    const int y = static_cast<int>(std::lround(to[i].y));
    if (x < 0 || y < 0 || x >= mask_.cols || y >= mask_.rows) continue;
    if (mask_.at<unsigned char>(y, x) == 0) continue;
    keep[i] = 1;
  }
  return keep;
}

}  // namespace aploop::vo
