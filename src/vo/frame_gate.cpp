#include "frame_gate.hpp"

#include <opencv2/core.hpp>

namespace aploop::vo {

bool FrameGate::usable(const cv::Mat& grey) const {
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev, mask_);
  return stddev[0] >= options_->min_frame_stddev && mean[0] >= 8 && mean[0] <= 247;
}

Admission FrameGate::admit(double t, const cv::Mat& grey,
                           const std::optional<Eigen::Quaterniond>& gyro) {
  // The rotation since the last used frame, across skipped frames too.
  Eigen::Quaterniond total = pending_gyro_;
  if (gyro)
    total = total * *gyro;
  else
    pending_gyro_valid_ = false;
  Admission a;
  if (!usable(grey)) {
    pending_gyro_ = total;
    a.bad_frames = ++bad_frames_;
    a.blackout = bad_frames_ == options_->max_bad_frames + 1;
    return a;
  }
  a.usable = true;
  if (pending_gyro_valid_) a.gyro = total;
  pending_gyro_ = Eigen::Quaterniond::Identity();
  pending_gyro_valid_ = true;
  a.long_gap = bad_frames_ > options_->max_bad_frames;
  bad_frames_ = 0;
  last_t_ = t;
  return a;
}

}  // namespace aploop::vo
