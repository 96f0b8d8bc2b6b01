// Robustness of the VO on a short rendered flight (issue 4): dropped frames,
// duplicated stamps, black and saturated frames, a blackout, a sudden fast
// rotation. Never NaN (checked on every frame by run()), never a crash;
// tracking loss is reported and followed by a re-initialisation.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "test_sequence.hpp"

namespace aploop::vo {
namespace {

using testing::evaluate_sim3;
using testing::indoor;
using testing::run;

TEST(OdometryRobustness, DroppedFramesStillTrack) {
  const auto& s = indoor();
  std::vector<cv::Mat> frames;
  std::vector<double> stamps;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    // Every 4th frame and a run of 3 after frame 70 are missing.
    if ((k % 4 == 3) || (k >= 70 && k < 73)) continue;
    frames.push_back(s.frames[k]);
    stamps.push_back(s.stamps[k]);
  }
  const auto r = run(s, frames, stamps);
  const auto e = evaluate_sim3(s, r.estimate);
  ASSERT_EQ(e.status, eval::EvalStatus::ok);
  EXPECT_EQ(r.counters.losses, 0u);
  EXPECT_LT(e.drift_percent, 3.0);
}

TEST(OdometryRobustness, DuplicatedStampsAreSkippedAndCounted) {
  const auto& s = indoor();
  std::vector<cv::Mat> frames;
  std::vector<double> stamps;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    frames.push_back(s.frames[k]);
    stamps.push_back(s.stamps[k]);
    if (k % 10 == 5) {  // the same frame twice, and an older stamp once
      frames.push_back(s.frames[k]);
      stamps.push_back(s.stamps[k]);
      frames.push_back(s.frames[k > 0 ? k - 1 : 0]);
      stamps.push_back(s.stamps[k > 0 ? k - 1 : 0]);
    }
  }
  const auto r = run(s, frames, stamps);
  EXPECT_EQ(r.counters.skipped_stamp, 2 * ((s.frames.size() + 4) / 10));
  EXPECT_EQ(r.counters.losses, 0u);
  const auto e = evaluate_sim3(s, r.estimate);
  ASSERT_EQ(e.status, eval::EvalStatus::ok);
  EXPECT_LT(e.drift_percent, 1.5);
}

TEST(OdometryRobustness, FewBlackOrSaturatedFramesAreSkippedWithoutLoss) {
  const auto& s = indoor();
  std::vector<cv::Mat> frames = s.frames;
  for (std::size_t k : {60u, 61u, 75u})
    frames[k] =
        cv::Mat(frames[k].size(), CV_8UC1, cv::Scalar(0));  // new buffer: s.frames is shared
  for (std::size_t k : {66u, 80u}) frames[k] = cv::Mat(frames[k].size(), CV_8UC1, cv::Scalar(255));
  const auto r = run(s, frames, s.stamps);
  EXPECT_EQ(r.counters.skipped_image, 5u);
  EXPECT_EQ(r.counters.losses, 0u);
  const auto e = evaluate_sim3(s, r.estimate);
  ASSERT_EQ(e.status, eval::EvalStatus::ok);
  EXPECT_LT(e.drift_percent, 3.0);
}

TEST(OdometryRobustness, BlackoutLosesTrackingAndReinitialises) {
  const auto& s = indoor();
  std::vector<cv::Mat> frames = s.frames;
  for (std::size_t k = 58; k < 72; ++k)
    frames[k] =
        cv::Mat(frames[k].size(), CV_8UC1, cv::Scalar(0));  // new buffer: s.frames is shared
  const auto r = run(s, frames, s.stamps);
  EXPECT_GE(r.counters.losses, 1u);
  bool reported = false;
  std::size_t last_valid = 0;
  for (std::size_t k = 0; k < r.results.size(); ++k) {
    if (r.results[k].event.find("tracking lost") != std::string::npos) reported = true;
    if (r.results[k].pose_valid) last_valid = k;
  }
  EXPECT_TRUE(reported);
  EXPECT_GE(r.counters.initialisations, 2u) << "no re-initialisation after the blackout";
  EXPECT_GT(last_valid, 72u);
}

// A sudden yaw of the body by `angle` between two frames: for the mirror
// camera (axis vertical, rotationally symmetric) that is a rotation of the
// image about its centre, so later frames are the rendered ones, rotated.
std::vector<cv::Mat> with_sudden_yaw(const testing::Sequence& s, std::size_t from, double angle) {
  std::vector<cv::Mat> frames(s.frames.size());  // fresh buffers: s.frames is shared
  const double c = 239.5;
  // A bearing seen at pixel p before is seen at R(angle) (p - c) + c after
  // (the mirror flips the image, so a yaw turns it the same way).
  const double co = std::cos(angle), si = std::sin(angle);
  const cv::Mat M =
      (cv::Mat_<double>(2, 3) << co, -si, c - co * c + si * c, si, co, c - si * c - co * c);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (k < from)
      frames[k] = s.frames[k];
    else
      cv::warpAffine(s.frames[k], frames[k], M, s.frames[k].size(), cv::INTER_LINEAR);
  }
  return frames;
}

TEST(OdometryRobustness, SuddenFastRotationIsTrackedWithTheGyroPrior) {
  const auto& s = indoor();
  // 14 degrees in one frame (7.5 rad/s). The patches turn with the image, so
  // far larger jumps defeat the translation-only LK model.
  const double angle = 0.25;
  const auto frames = with_sudden_yaw(s, 70, angle);
  std::vector<std::optional<Eigen::Quaterniond>> gyro(frames.size());
  for (std::size_t k = 1; k < frames.size(); ++k) {
    // Body rotation between frames from the ground truth plus the jump.
    Eigen::Matrix3d rel = s.truth[k - 1].linear().transpose() * s.truth[k].linear();
    if (k == 70) rel = rel * so3::exp({0, 0, angle});
    gyro[k] = Eigen::Quaterniond(rel);
  }
  const auto with_prior = run(s, frames, s.stamps, {}, gyro);
  EXPECT_EQ(with_prior.counters.losses, 0u);
  // The estimated yaw jump at frame 70 matches.
  const auto& before = with_prior.results[69];
  const auto& after = with_prior.results[70];
  ASSERT_TRUE(before.pose_valid && after.pose_valid);
  const Eigen::Matrix3d est = before.pose.linear().transpose() * after.pose.linear();
  const Eigen::Matrix3d truth =
      s.truth[69].linear().transpose() * s.truth[70].linear() * so3::exp({0, 0, angle});
  EXPECT_LT(so3::log(est.transpose() * truth).norm(), 0.01);

  // Without the prior the pipeline may lose tracking, but then it says so and
  // re-initialises; it never returns garbage silently.
  const auto blind = run(s, frames, s.stamps);
  if (blind.counters.losses == 0) {
    const Eigen::Matrix3d est_blind =
        blind.results[69].pose.linear().transpose() * blind.results[70].pose.linear();
    EXPECT_LT(so3::log(est_blind.transpose() * truth).norm(), 0.05);
  } else {
    EXPECT_GE(blind.counters.initialisations, 2u);
  }
}

TEST(OdometryRobustness, WrongFrameSizeIsAClearError) {
  const auto& s = indoor();
  Odometry vo(*s.camera.model, s.camera.T_body_cam, {});
  try {
    (void)vo.process(0.0, cv::Mat::zeros(100, 80, CV_8UC1));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("480x480"), std::string::npos) << e.what();
  }
  OdometryOptions bad;
  bad.window = 1;
  EXPECT_THROW(Odometry(*s.camera.model, s.camera.T_body_cam, bad), Error);
}

}  // namespace
}  // namespace aploop::vo
