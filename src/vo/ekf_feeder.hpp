#pragma once
// Private to the vo module. Feeds the EKF (ekf.hpp) along a run: starts it at
// rest at the first frame (attitude from gravity), propagates it with the IMU
// up to every frame, gives the gyro rotation prior between frames, and hands
// it the VO motions, re-cloning at every new VO segment.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "aploop/vo/ekf.hpp"
#include "aploop/vo/imu_sample.hpp"
#include "aploop/vo/odometry.hpp"
#include "aploop/vo/run.hpp"

namespace aploop::vo {

/// The samples the EKF would accept (finite, within its ranges, in time
/// order): the gyro prior integrates these, since a single spike would
/// otherwise turn the prediction (and the tracking) around.
std::vector<ImuSample> clean_imu(const std::vector<ImuSample>& imu, const EkfOptions& options);

class EkfFeeder {
 public:
  EkfFeeder(const std::vector<ImuSample>& imu, const RunOptions& options);

  /// Before the frame at `t` is processed (a stamp after the last used
  /// frame `last_frame_t`, or -1e300 before the first): initialises or
  /// propagates; returns the gyro prior when options.gyro_prior.
  std::optional<Eigen::Quaterniond> before_frame(double t, double last_frame_t);
  /// After a used frame: the VO result goes in. Returns a message when the
  /// EKF refused the motion for another reason than its gate.
  std::optional<std::string> after_frame(const FrameResult& r);

  [[nodiscard]] const Ekf& ekf() const { return ekf_; }

 private:
  const std::vector<ImuSample>* imu_;
  const RunOptions* options_;
  Ekf ekf_;
  std::vector<ImuSample> clean_;
  std::size_t next_imu_ = 0;
  bool first_segment_ = true;
  bool awaiting_first_motion_ = true;
};

}  // namespace aploop::vo
