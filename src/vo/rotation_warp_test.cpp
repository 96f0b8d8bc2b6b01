// The rotation-warped LK: a cata image rotated by 30 degrees about the
// optical axis (through the camera model) is followed with the patches
// warped by the predicted rotation and lost or biased without.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/vo/depth_filter.hpp"
#include "aploop/vo/feature_detector.hpp"
#include "aploop/vo/feature_tracker.hpp"
#include "frame_history.hpp"
#include "track_set.hpp"

namespace aploop::vo {
namespace {

cv::Mat warp_texture(int w, int h, unsigned seed) {
  cv::Mat noise(h, w, CV_8UC1);
  cv::theRNG().state = seed;
  cv::randu(noise, 0, 255);
  cv::Mat img;
  cv::GaussianBlur(noise, img, {0, 0}, 2.0);
  cv::normalize(img, img, 0, 255, cv::NORM_MINMAX);
  return img;
}

// The image the camera sees after rotating by R_prev_cur: each pixel of the
// new image looks along b_cur, which the old camera saw at
// project(R_prev_cur b_cur).
cv::Mat rotated_view(const camera::CameraModel& cam, const cv::Mat& prev,
                     const Eigen::Matrix3d& R_prev_cur) {
  cv::Mat mx(prev.size(), CV_32FC1, cv::Scalar(-1)), my(prev.size(), CV_32FC1, cv::Scalar(-1));
  for (int y = 0; y < prev.rows; ++y) {
    for (int x = 0; x < prev.cols; ++x) {
      const auto b = cam.unproject({x, y});
      if (!b.valid) continue;
      const auto p = cam.project(R_prev_cur * b.bearing);
      if (!p.valid) continue;
      mx.at<float>(y, x) = static_cast<float>(p.pixel.x());
      my.at<float>(y, x) = static_cast<float>(p.pixel.y());
    }
  }
  cv::Mat out;
  cv::remap(prev, out, mx, my, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

struct Outcome {
  /// `total`: features whose true new position is inside the detector's
  /// (eroded) mask, so the patch is still in view; `tracked` counts those.
  int tracked = 0, total = 0;
  double median_error = 0;  ///< [px] of the tracked ones
};

Outcome track_rotation(bool warp, double angle_deg, const Eigen::Vector3d& axis) {
  const auto cam = camera::make_camera("cata480");
  // Black outside the mirror's annulus, as a rendered cata image.
  cv::Mat prev = warp_texture(480, 480, 7);
  prev.setTo(0, cam.model->mask() == 0);
  const Eigen::Matrix3d R(
      Eigen::AngleAxisd(angle_deg * std::numbers::pi / 180.0, axis.normalized()));
  const cv::Mat next = rotated_view(*cam.model, prev, R);
  FeatureDetector detector(*cam.model, {});
  TrackerOptions options;
  options.rotation_warp = warp;
  FeatureTracker tracker(detector.mask(), options);
  DepthFilter depth_filter({});
  FrameHistory history;
  history.push(0.0, Eigen::Isometry3d::Identity());
  TrackSet tracks(*cam.model, detector, tracker, depth_filter, history);
  tracks.add(prev, 0, 1.0);
  std::vector<Eigen::Vector2d> truth;
  std::vector<int> ids;
  Outcome out;
  for (const auto& t : tracks.tracks()) {
    // The same direction seen by the rotated camera.
    const auto p = cam.model->project(R.transpose() * t.bearing);
    if (!p.valid) continue;
    const int x = static_cast<int>(std::lround(p.pixel.x()));
    const int y = static_cast<int>(std::lround(p.pixel.y()));
    if (detector.mask().at<unsigned char>(y, x) == 0) continue;
    truth.push_back(p.pixel);
    ids.push_back(t.id);
  }
  out.total = static_cast<int>(ids.size());
  tracks.set_previous(tracker.build(prev));
  history.push(1.0, Eigen::Isometry3d::Identity());
  tracks.track(tracker.build(next), R, 1, true, 0);
  std::vector<double> errors;
  for (const auto& t : tracks.tracks()) {
    const auto k = static_cast<std::size_t>(std::find(ids.begin(), ids.end(), t.id) - ids.begin());
    errors.push_back((t.pixel - truth[k]).norm());
  }
  out.tracked = static_cast<int>(errors.size());
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    out.median_error = errors[errors.size() / 2];
  }
  return out;
}

TEST(RotationWarp, TracksAPatchRotatedBy30DegreesThroughTheCameraModel) {
  // Yaw of the upward-looking cata camera: every patch turns by 30 degrees
  // in the image, while the rotation prior predicts each position exactly.
  const Eigen::Vector3d yaw(0, 0, 1);
  const Outcome with = track_rotation(true, 30.0, yaw);
  const Outcome without = track_rotation(false, 30.0, yaw);
  std::printf(
      "[ figures  ] 30 deg yaw: warped LK keeps %d / %d (median error %.3f px),"
      " translation-only %d / %d (median error %.3f px)\n",
      with.tracked, with.total, with.median_error, without.tracked, without.total,
      without.median_error);
  ASSERT_GT(with.total, 100);
  EXPECT_GE(with.tracked, with.total * 9 / 10);
  EXPECT_LT(with.median_error, 0.1);
  // Without the warp most are lost (the forward-backward check or the patch
  // error) and the survivors are biased by far more than sub-pixel.
  EXPECT_LT(without.tracked, without.total / 2);
  EXPECT_GT(without.median_error, 5 * with.median_error);
}

TEST(RotationWarp, RollThroughTheMirrorAndSmallRotationsStayExact) {
  // A 20 degree roll shears and scales the patches differently over the
  // annulus: the per-patch affine of the camera model follows them (some
  // are lost where the annulus' edges cut through a patch).
  const Outcome roll = track_rotation(true, 20.0, Eigen::Vector3d(1, 0.3, 0));
  std::printf("[ figures  ] 20 deg roll: warped LK keeps %d / %d (median error %.3f px)\n",
              roll.tracked, roll.total, roll.median_error);
  EXPECT_GE(roll.tracked, roll.total * 8 / 10);
  EXPECT_LT(roll.median_error, 0.15);
  // Below warp_min the OpenCV path runs; 0.5 degrees is kept either way.
  const Outcome small_on = track_rotation(true, 0.5, Eigen::Vector3d(0, 0, 1));
  const Outcome small_off = track_rotation(false, 0.5, Eigen::Vector3d(0, 0, 1));
  EXPECT_GE(small_on.tracked, small_on.total * 9 / 10);
  EXPECT_GE(small_off.tracked, small_off.total * 9 / 10);
  EXPECT_LT(small_on.median_error, 0.1);
}

}  // namespace
}  // namespace aploop::vo
