#include "aploop/robot/evo_ekf.hpp"

#include <cmath>
#include <limits>

#include "aploop/core/validate.hpp"
#include "aploop/vo/imu_integration.hpp"

namespace aploop::robot {

std::string EvoEkfOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(ekf.validate(v.child("ekf")));
  v.positive("static_window_s", static_window_s);
  v.fail_if(min_static_samples < 1, "min_static_samples must be >= 1");
  v.positive("initial_scale", initial_scale);
  v.non_negative("initial_scale_log_sigma", initial_scale_log_sigma);
  v.non_negative("first_scale_log_sigma", first_scale_log_sigma);
  v.non_negative("lost_scale_log_sigma", lost_scale_log_sigma);
  v.positive("max_replay_s", max_replay_s);
  v.positive("max_imu_only_s", max_imu_only_s);
  return v.message();
}

EvoEkf::EvoEkf(EvoEkfOptions options, const Eigen::Vector3d& start_position, double start_yaw)
    : options_(std::move(options)),
      start_p_(start_position),
      start_yaw_(start_yaw),
      delayed_(options_.ekf),
      current_(options_.ekf),
      vision_stamp_(-std::numeric_limits<double>::infinity()),
      fused_stamp_(-std::numeric_limits<double>::infinity()) {
  require_valid(options_.validate());
}

void EvoEkf::add_imu(const vo::ImuSample& s) {
  ++counters_.imu;
  if (s.t <= last_imu_t_) return;  // out of order or repeated: never buffered
  last_imu_t_ = s.t;
  buffer_.push_back(s);
  last_gyro_ = s.gyro;
  if (!started_) {
    // Kept for the alignment at EVO's first frame (which may be older).
    while (buffer_.front().t < s.t - std::max(options_.max_replay_s, options_.static_window_s))
      buffer_.pop_front();
    if (pending_start_) start(*pending_start_);
    return;
  }
  current_.propagate(s);
  // Without vision for long, the oldest samples go into the delayed filter
  // (its clone stays at the last frame): the buffer stays bounded.
  while (buffer_.front().t < s.t - options_.max_replay_s) {
    delayed_.propagate(buffer_.front());
    buffer_.pop_front();
  }
}

void EvoEkf::start(double t) {
  std::vector<vo::ImuSample> still;
  for (const vo::ImuSample& s : buffer_)
    if (std::abs(s.t - t) <= options_.static_window_s) still.push_back(s);
  if (still.size() < options_.min_static_samples) {
    pending_start_ = t;  // tried again with the next IMU samples
    return;
  }
  pending_start_.reset();
  const vo::StaticAlignment align = vo::align_static(still);
  // Roll and pitch from gravity; the heading is the take-off pad's (yaw is
  // unobservable from the IMU, and the mission is given in the pad's frame).
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::AngleAxisd(start_yaw_, Eigen::Vector3d::UnitZ())) *
      align.q_world_body;
  // The sample just before t is the one the first step starts from.
  while (!buffer_.empty() && buffer_.front().t <= t) {
    delayed_.propagate(buffer_.front());  // not initialised: only remembered
    buffer_.pop_front();
  }
  vo::EkfInitialSigmas sigmas;
  sigmas.log_scale = options_.initial_scale_log_sigma;
  delayed_.initialise(t, q.normalized(), start_p_, Eigen::Vector3d::Zero(), options_.initial_scale,
                      sigmas, align.gyro_bias);
  started_ = true;
  imu_only_since_ = t;
  vision_stamp_ = t;
  ++counters_.segments;
  first_segment_ = false;
  rebuild_current();
}

std::optional<std::string> EvoEkf::add_vision(const EvoMeasurement& m) {
  ++counters_.vision;
  if (!started_) {
    // The filter starts at EVO's first reference frame: its motions are
    // measured from there, so the clone must sit at that exposure.
    if (m.segment_start) start(m.t);
    return std::nullopt;
  }
  if (m.skipped) return std::nullopt;
  if (m.t < delayed_.time() - options_.ekf.stamp_tolerance) {
    ++counters_.stale;
    return std::nullopt;
  }
  // The delayed filter to the exposure time, through the buffered IMU.
  while (!buffer_.empty() && buffer_.front().t <= m.t) {
    delayed_.propagate(buffer_.front());
    buffer_.pop_front();
  }
  delayed_.propagate_to(m.t);
  std::optional<std::string> problem;
  if (m.segment_start) {
    ++counters_.segments;
    delayed_.reclone();
    if (!first_segment_) delayed_.reset_scale(delayed_.scale(), options_.lost_scale_log_sigma);
    first_segment_ = false;
    awaiting_first_motion_ = true;
  } else if (m.motion) {
    if (awaiting_first_motion_) {
      // The IMU's displacement over EVO's initialisation against the VO's
      // gives the first scale (much closer than the prior).
      const double vo_len = m.motion->translation.norm();
      const double imu_len = (delayed_.state().p - delayed_.state().p_clone).norm();
      if (vo_len > 0 && imu_len > 0 && std::isfinite(imu_len / vo_len))
        delayed_.reset_scale(imu_len / vo_len, options_.first_scale_log_sigma);
      awaiting_first_motion_ = false;
    }
    const vo::VoUpdateResult u = delayed_.update(*m.motion);
    if (u.accepted) {
      ++counters_.motions_fused;
      fused_stamp_ = vision_stamp_ = m.t;
      imu_only_since_ = m.t;
    } else if (u.reason == vo::VoStatus::kGated) {
      ++counters_.motions_gated;
    } else {
      ++counters_.motions_refused;
      problem = std::string("EKF refused EVO's motion: ") + vo::to_string(u.reason);
    }
  } else if (!m.tracking && m.t - imu_only_since_ <= options_.max_imu_only_s) {
    vision_stamp_ = std::max(vision_stamp_, m.t);  // EVO alive, still initialising
  }
  rebuild_current();
  return problem;
}

std::optional<Eigen::Isometry3d> EvoEkf::chain_vision(const EvoMeasurement& m) {
  if (!started_ || m.skipped) return std::nullopt;
  bool first = false;
  if (!chain_) {
    chain_ = delayed_.pose();
    chain_t_ = delayed_.time();
    first = true;
  }
  if (m.segment_start) chain_broken_ = true;
  if (chain_broken_ || !m.motion) return std::nullopt;
  // The first link may start a frame before the delayed filter's time (its
  // last frame had no motion): within 0.1 s the pose there is close enough.
  const double gap = std::abs(m.motion->t_prev - chain_t_);
  if (gap > (first ? 0.1 : options_.ekf.stamp_tolerance)) return std::nullopt;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = m.motion->rotation.toRotationMatrix();
  motion.translation() = current_.scale() * m.motion->translation;
  *chain_ = *chain_ * motion;
  chain_t_ = m.t;
  return chain_;
}

void EvoEkf::rebuild_current() {
  current_ = delayed_;
  for (const vo::ImuSample& s : buffer_) current_.propagate(s);
  counters_.replayed += static_cast<long>(buffer_.size());
}

EstimatedState EvoEkf::state() const {
  EstimatedState e;
  e.t = current_.time();
  e.p_world = current_.position();
  e.v_world = current_.velocity();
  e.q_world_body = current_.orientation();
  e.w_body = last_gyro_ - current_.gyro_bias();
  return e;
}

}  // namespace aploop::robot
