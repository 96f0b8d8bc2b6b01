#include "ekf_feeder.hpp"

#include <cmath>
#include <string>

#include "aploop/vo/imu_integration.hpp"

namespace aploop::vo {

std::vector<ImuSample> clean_imu(const std::vector<ImuSample>& imu, const EkfOptions& options) {
  std::vector<ImuSample> clean;
  clean.reserve(imu.size());
  for (const auto& s : imu) {
    if (!s.gyro.allFinite() || !s.accel.allFinite() || !std::isfinite(s.t)) continue;
    if (s.gyro.norm() > options.max_gyro || s.accel.norm() > options.max_accel) continue;
    if (!clean.empty() && s.t <= clean.back().t) continue;
    clean.push_back(s);
  }
  return clean;
}

EkfFeeder::EkfFeeder(const std::vector<ImuSample>& imu, const RunOptions& options)
    : imu_(&imu), options_(&options), ekf_(options.ekf), clean_(clean_imu(imu, options.ekf)) {}

std::optional<Eigen::Quaterniond> EkfFeeder::before_frame(double t, double last_frame_t) {
  const std::vector<ImuSample>& imu = *imu_;
  std::optional<Eigen::Quaterniond> gyro;
  if (!ekf_.initialised()) {
    // At rest at the start: attitude from gravity, position and velocity 0.
    std::vector<ImuSample> still;
    for (const auto& s : clean_) {
      if (std::abs(s.t - t) <= options_->static_window_s) still.push_back(s);
    }
    if (!still.empty()) {
      const auto align = align_static(still);
      EkfInitialSigmas sigmas;
      sigmas.log_scale = options_->initial_scale_log_sigma;
      ekf_.initialise(t, align.q_world_body, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                      options_->initial_scale, sigmas, align.gyro_bias);
    }
    while (next_imu_ < imu.size() && imu[next_imu_].t <= t) ++next_imu_;
  } else {
    while (next_imu_ < imu.size() && imu[next_imu_].t <= t) ekf_.propagate(imu[next_imu_++]);
    ekf_.propagate_to(t);
    if (options_->gyro_prior && last_frame_t > -1e300) {
      gyro = integrate_rotation(clean_, last_frame_t, t, ekf_.gyro_bias());
    }
  }
  return gyro;
}

std::optional<std::string> EkfFeeder::after_frame(const FrameResult& r) {
  if (r.segment_start) {
    // A new VO reference: its motions are measured from this frame, with
    // a new arbitrary scale after a re-initialisation.
    ekf_.reclone();
    if (!first_segment_) ekf_.reset_scale(ekf_.scale(), 0.5);
    first_segment_ = false;
  } else if (r.motion) {
    if (awaiting_first_motion_) {
      // The first VO motion after the start at rest: the IMU-only
      // displacement over the initialisation gives a first scale, much
      // closer than the prior (the VO unit is the median scene depth).
      const double vo_len = r.motion->translation.norm();
      const double imu_len = (ekf_.state().p - ekf_.state().p_clone).norm();
      if (vo_len > 0 && imu_len > 0 && std::isfinite(imu_len / vo_len)) {
        ekf_.reset_scale(imu_len / vo_len, options_->first_scale_log_sigma);
      }
      awaiting_first_motion_ = false;
    }
    const auto u = ekf_.update(*r.motion);
    if (!u.accepted && u.reason != VoStatus::kGated) {
      return std::string("EKF refused the VO motion: ") + to_string(u.reason);
    }
  }
  return std::nullopt;
}

}  // namespace aploop::vo
