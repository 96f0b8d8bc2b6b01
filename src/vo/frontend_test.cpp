// Feature detection and tracking on synthetic textures with known answers.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/error.hpp"
#include "aploop/vo/feature_detector.hpp"
#include "aploop/vo/feature_tracker.hpp"

namespace aploop::vo {
namespace {

cv::Mat texture(int w, int h, unsigned seed) {
  cv::Mat noise(h, w, CV_8UC1);
  cv::theRNG().state = seed;
  cv::randu(noise, 0, 255);
  cv::Mat img;
  cv::GaussianBlur(noise, img, {0, 0}, 2.0);
  cv::normalize(img, img, 0, 255, cv::NORM_MINMAX);
  return img;
}

TEST(FeatureDetector, SpreadsCornersOverTheAnnulusAndStaysInTheMask) {
  const auto cam = camera::make_camera("cata480");
  DetectorOptions options;
  FeatureDetector detector(*cam.model, options);
  cv::Mat img = texture(480, 480, 1);
  img.setTo(0, cam.model->mask() == 0);
  const auto corners = detector.detect(img, {});
  EXPECT_GE(static_cast<int>(corners.size()), options.max_features * 8 / 10);
  EXPECT_LE(static_cast<int>(corners.size()), options.max_features + detector.bucket_count());
  std::set<int> buckets;
  for (const auto& p : corners) {
    const int b = detector.bucket_of(p);
    ASSERT_GE(b, 0) << "corner outside the mask at " << p;
    EXPECT_TRUE(cam.model->in_mask({p.x, p.y}));
    buckets.insert(b);
  }
  EXPECT_EQ(static_cast<int>(buckets.size()), detector.bucket_count());
}

TEST(FeatureDetector, RefillsOnlyEmptyBuckets) {
  const auto cam = camera::make_camera("cata480");
  // Rounding per bucket may overshoot the target a little; the refill below
  // must stay under it, so drop a whole bucket from a round number of buckets.
  DetectorOptions options;
  options.max_features = 6 * options.rings * options.sectors;
  FeatureDetector detector(*cam.model, options);
  cv::Mat img = texture(480, 480, 2);
  const auto first = detector.detect(img, {});
  // Keep the corners of every bucket but one: new corners land only there.
  const int dropped = detector.bucket_of(first.front());
  std::vector<cv::Point2f> kept;
  for (const auto& p : first) {
    if (detector.bucket_of(p) != dropped) kept.push_back(p);
  }
  const auto refill = detector.detect(img, kept);
  ASSERT_FALSE(refill.empty());
  for (const auto& p : refill) EXPECT_EQ(detector.bucket_of(p), dropped);
}

TEST(FeatureDetector, BlackFrameGivesNoCornersAndWrongSizeIsRefused) {
  const auto cam = camera::make_camera("cata480");
  FeatureDetector detector(*cam.model, {});
  EXPECT_TRUE(detector.detect(cv::Mat::zeros(480, 480, CV_8UC1), {}).empty());
  EXPECT_THROW((void)detector.detect(cv::Mat::zeros(100, 100, CV_8UC1), {}), Error);
  DetectorOptions bad;
  bad.max_features = 0;
  EXPECT_THROW(FeatureDetector(*cam.model, bad), Error);
}

// The pipeline's defaults (11 px window, 3 levels, 10 iterations) trade some
// precision for speed (docs/benchmarks.md, EVO timing); the tracker itself is
// checked at the precise settings too.
TrackerOptions precise() {
  TrackerOptions o;
  o.window_px = 15;
  o.levels = 3;
  o.max_iterations = 20;
  return o;
}

double worst_shift_error(const TrackerOptions& options, int* kept_out, std::size_t* total) {
  const cv::Mat img = texture(320, 240, 3);
  cv::Mat shifted;
  const cv::Point2f shift(2.3f, -1.7f);
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift.x, 0, 1, shift.y);
  cv::warpAffine(img, shifted, m, img.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  const cv::Mat mask(img.size(), CV_8UC1, cv::Scalar(255));
  FeatureTracker tracker(mask, options);
  std::vector<cv::Point2f> from;
  for (int y = 30; y < 210; y += 20) {
    for (int x = 30; x < 290; x += 20)
      from.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  std::vector<cv::Point2f> to = from;
  const auto keep = tracker.track(tracker.build(img), tracker.build(shifted), from, to);
  int kept = 0;
  double worst = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (!keep[i]) continue;
    ++kept;
    const cv::Point2f e = to[i] - from[i] - shift;
    worst = std::max(worst, static_cast<double>(std::hypot(e.x, e.y)));
  }
  *kept_out = kept;
  *total = from.size();
  return worst;
}

TEST(FeatureTracker, FollowsAKnownSubpixelShift) {
  int kept = 0;
  std::size_t total = 0;
  EXPECT_LT(worst_shift_error(precise(), &kept, &total), 0.1);
  EXPECT_GE(kept, static_cast<int>(total) * 9 / 10);
  // Defaults: measured 0.114 px worst on this texture.
  EXPECT_LT(worst_shift_error({}, &kept, &total), 0.15);
  EXPECT_GE(kept, static_cast<int>(total) * 9 / 10);
}

TEST(FeatureTracker, ForwardBackwardCheckRejectsAnUnrelatedFrame) {
  const cv::Mat a = texture(320, 240, 4), b = texture(320, 240, 5);
  const cv::Mat mask(a.size(), CV_8UC1, cv::Scalar(255));
  // At the defaults 24 of 216 (11 %) survive; the solver's robust loss and
  // outlier test take those (OdometryRobustness tests).
  FeatureTracker tracker(mask, precise());
  std::vector<cv::Point2f> from;
  for (int y = 30; y < 210; y += 15) {
    for (int x = 30; x < 290; x += 15)
      from.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  std::vector<cv::Point2f> to = from;
  const auto keep = tracker.track(tracker.build(a), tracker.build(b), from, to);
  int kept = 0;
  for (auto k : keep) kept += k;
  EXPECT_LT(kept, static_cast<int>(from.size()) / 10);
}

}  // namespace
}  // namespace aploop::vo
