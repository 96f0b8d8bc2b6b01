#pragma once
// The FlyPi's state estimate from EVO and the IMU: vo::Ekf (the vo module's
// error-state EKF with a stochastic clone and a log-scale state, ekf.hpp)
// run live, with the latency of the vision measurements handled by
// buffering and replaying the IMU (not by state augmentation):
//
// - a *delayed* filter stands at the exposure time of the newest EVO frame
//   fused; every IMU sample newer than that is kept in a buffer;
// - the *current* filter is the delayed one propagated through the buffer
//   to the newest IMU sample: what the controller flies on, at IMU rate;
// - an EVO measurement (its motion from the previous frame, stamped with
//   the frames' exposure times) propagates the delayed filter through the
//   buffered samples up to its exposure time, updates it there, and the
//   current filter is rebuilt by replaying the samples after it. The
//   measurement is thus fused at the time the image was taken, however late
//   it arrives (up to max_replay_s; older ones are stale).
//
// Metric scale, as vo's offline fusion does it (ekf_feeder.cpp): the VO
// translation times lambda is metric, lambda a filter state. It starts from
// the IMU: at EVO's first motion after its (monocular, two-view)
// initialisation, lambda := IMU displacement over the initialisation / VO
// displacement, with log-sigma first_scale_log_sigma; the EKF then refines
// it from every VO translation against the accelerometer. Until that first
// motion (EVO is still initialising on the climb-out) the estimate is the
// IMU alone. After a VO loss (a new segment, new arbitrary scale) lambda is
// reset with log-sigma 0.5, again as offline.
//
// The world frame is the mission's: the filter starts, at the exposure of
// EVO's first frame, at the known take-off pose (position and heading, as a
// real robot is placed on its pad), with roll and pitch and the gyro bias
// from the IMU at rest around that time (vo::align_static).

#include <Eigen/Geometry>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/robot/evo_measurement.hpp"
#include "aploop/robot/quad_controller.hpp"
#include "aploop/vo/ekf.hpp"
#include "aploop/vo/imu_sample.hpp"

namespace aploop::robot {

struct EvoEkfOptions {
  vo::EkfOptions ekf;
  double static_window_s = 0.2;  ///< IMU samples within this of the first frame align the start.
  std::size_t min_static_samples = 5;
  double initial_scale = 1.0;  ///< lambda before the first motion ...
  double initial_scale_log_sigma = 1.5;
  double first_scale_log_sigma = 0.5;  ///< ... and after the IMU's first scale.
  double lost_scale_log_sigma = 0.5;   ///< After a VO loss.
  /// Buffered IMU older than this behind the newest sample is fused into
  /// the delayed filter without waiting for vision [s]: an EVO measurement
  /// older than that is stale.
  double max_replay_s = 1.0;
  /// While EVO initialises (no motion yet), its frames count as fresh for
  /// the supervisor for this long after the filter's start or its last
  /// fused motion [s]: the climb-out flies on the IMU alone, but not for
  /// longer than this.
  double max_imu_only_s = 3.0;
  [[nodiscard]] std::string validate(std::string_view owner = "evo_ekf") const;
};

struct EvoEkfCounters {
  long imu = 0, vision = 0, motions_fused = 0, motions_gated = 0, motions_refused = 0;
  long segments = 0, stale = 0, replayed = 0;
};

class EvoEkf {
 public:
  /// The take-off pose: position [m] and heading [rad] in the mission frame.
  EvoEkf(EvoEkfOptions options, const Eigen::Vector3d& start_position, double start_yaw);

  /// One IMU sample (in time order; out-of-order ones are counted by vo::Ekf
  /// and dropped).
  void add_imu(const vo::ImuSample& sample);
  /// One EVO result. Returns a message when the EKF refused a motion for
  /// another reason than its gate (a bug or a broken measurement).
  std::optional<std::string> add_vision(const EvoMeasurement& m);

  /// Without the IMU (it failed): EVO's motion chained onto the pose of the
  /// previous frame, at the present scale, starting from the delayed
  /// filter's pose at its last frame. Nothing for a frame without a motion
  /// or after a VO loss (a new segment has no link to the old frames).
  std::optional<Eigen::Isometry3d> chain_vision(const EvoMeasurement& m);

  /// The filter has started (EVO's first frame met enough IMU samples).
  [[nodiscard]] bool ready() const { return started_; }
  /// The current estimate (at the newest IMU sample).
  [[nodiscard]] EstimatedState state() const;
  /// Exposure time of the newest EVO frame that counts as fresh: a fused
  /// motion, or an initialising frame within max_imu_only_s (see options).
  /// -infinity before the start.
  [[nodiscard]] double vision_stamp() const { return vision_stamp_; }
  /// Exposure time of the newest fused motion (-infinity: none yet).
  [[nodiscard]] double fused_stamp() const { return fused_stamp_; }
  [[nodiscard]] double scale() const { return current_.scale(); }
  [[nodiscard]] const vo::Ekf& current() const { return current_; }
  [[nodiscard]] const EvoEkfCounters& counters() const { return counters_; }

 private:
  void start(double t);
  void rebuild_current();

  EvoEkfOptions options_;
  Eigen::Vector3d start_p_;
  double start_yaw_;
  vo::Ekf delayed_, current_;
  std::deque<vo::ImuSample> buffer_;     ///< Samples after delayed_.time().
  std::optional<double> pending_start_;  ///< EVO's first frame, waiting for IMU samples.
  bool started_ = false, first_segment_ = true, awaiting_first_motion_ = true;
  double vision_stamp_, fused_stamp_, imu_only_since_ = 0.0;
  double last_imu_t_ = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();
  EvoEkfCounters counters_;
  std::optional<Eigen::Isometry3d> chain_;  ///< T_world_body at chain_t_ (chain_vision).
  double chain_t_ = 0.0;
  bool chain_broken_ = false;
};

}  // namespace aploop::robot
