#include "window_feeder.hpp"

#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/vo/vi_initialisation.hpp"

namespace aploop::vo {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxPending = 40;

std::vector<KeyframeObservation> observations_of(const std::vector<TrackedFeature>& now) {
  std::vector<KeyframeObservation> obs;
  obs.reserve(now.size());
  for (const auto& f : now) {
    KeyframeObservation o;
    o.track_id = f.track_id;
    o.bearing = f.bearing;
    if (f.has_depth) o.point_world = f.position;
    obs.push_back(o);
  }
  return obs;
}

int with_depth(const std::vector<KeyframeObservation>& obs) {
  int n = 0;
  for (const auto& o : obs) n += o.point_world ? 1 : 0;
  return n;
}

}  // namespace

bool init_scales_agree(const std::deque<double>& scales, const WindowOptions& o) {
  if (scales.size() < static_cast<std::size_t>(o.init_agreement_attempts)) return false;
  const auto [lo, hi] = std::minmax_element(scales.begin(), scales.end());
  return *hi - *lo <= o.init_agreement * scales.back();
}

void WindowFeeder::log_keyframe(const std::vector<KeyframeObservation>& obs,
                                const WindowSolveStats& st) {
  WindowKeyframeLog l;
  const NavState s = window_->latest();
  l.t = window_->latest_t();
  l.R = s.R;
  l.p = s.p;
  l.v = s.v;
  l.bg = s.bg;
  l.ba = s.ba;
  l.tracked = static_cast<int>(obs.size());
  l.with_depth = with_depth(obs);
  l.features = st.features;
  l.residuals = st.residuals;
  l.iterations = st.iterations;
  l.dropped = st.dropped;
  l.converged = st.converged;
  l.initial_cost = st.initial_cost;
  l.final_cost = st.final_cost;
  l.prior_rank = st.prior_rank;
  l.scale = scale_;
  l.cpu = st.cpu;
  counters_.log.push_back(l);
  if (!st.marginalised) return;
  // The marginalised keyframe's last estimate, on its own entry.
  for (auto it = counters_.log.rbegin(); it != counters_.log.rend(); ++it) {
    if (it->t != st.marginalised->first) continue;
    it->marginalised = true;
    it->R_last = st.marginalised->second.R;
    it->p_last = st.marginalised->second.p;
    it->v_last = st.marginalised->second.v;
    break;
  }
}

WindowFeeder::WindowFeeder(std::vector<ImuSample> clean_imu, const Eigen::Isometry3d& T_body_cam,
                           const RunOptions& options)
    : imu_(std::move(clean_imu)),
      T_body_cam_(T_body_cam),
      options_(&options),
      gravity_(0, 0, -options.window.init.gravity) {}

bool WindowFeeder::is_keyframe(const FrameResult& r, const std::vector<TrackedFeature>& now) const {
  if (!last_kf_t_) return true;
  const WindowOptions& o = options_->window;
  const double dt = r.t - *last_kf_t_;
  if (dt < o.min_interval_s) return false;
  if (dt >= o.max_interval_s) return true;
  // Rotation-compensated parallax: the last keyframe's bearing turned into
  // the current camera frame by the VO rotation, against the bearing now.
  const Eigen::Matrix3d R_bc = T_body_cam_.linear();
  const Eigen::Matrix3d R_now_kf =
      R_bc.transpose() * r.pose.linear().transpose() * last_kf_vo_.linear() * R_bc;
  std::vector<double> angles;
  for (const auto& f : now) {
    const auto it = last_kf_bearings_.find(f.track_id);
    if (it == last_kf_bearings_.end()) continue;
    const double c = std::clamp((R_now_kf * it->second).dot(f.bearing), -1.0, 1.0);
    angles.push_back(std::acos(c) * 180.0 / kPi);
  }
  if (static_cast<double>(angles.size()) <
      o.min_tracked_fraction * static_cast<double>(last_kf_bearings_.size())) {
    return true;
  }
  return !angles.empty() && median(angles) > o.min_parallax_deg;
}

void WindowFeeder::remember_keyframe(double t, const Eigen::Isometry3d& T_vo_body,
                                     const std::vector<TrackedFeature>& now) {
  last_kf_t_ = t;
  last_kf_vo_ = T_vo_body;
  last_kf_bearings_.clear();
  for (const auto& f : now) last_kf_bearings_[f.track_id] = f.bearing;
  ++counters_.keyframes;
}

bool WindowFeeder::try_initialise(WindowFrameOutput& out) {
  const WindowOptions& o = options_->window;
  if (static_cast<int>(pending_.size()) < o.init_keyframes ||
      pending_.back().t - pending_.front().t < o.init_min_s) {
    return false;
  }
  ++counters_.init_attempts;
  std::vector<ViKeyframe> kfs;
  for (const auto& p : pending_)
    kfs.push_back({p.t, p.T_vo_body.linear(), p.T_vo_body.translation()});
  ViInitResult init;
  try {
    init = initialise_visual_inertial(kfs, imu_, o.init);
  } catch (const Error&) {
    // Not enough excitation yet: tried again at the next keyframe.
    init_scales_.clear();
    return false;
  }
  if (std::abs(init.gravity_unrefined - o.init.gravity) > o.init_gravity_tolerance) {
    init_scales_.clear();
    return false;
  }
  // The linear solve takes the accelerometer bias as zero. Where the flight
  // barely accelerates (a street at constant speed) a bias of the size the
  // window's prior allows moves the scale by tens of percent: urban canyon
  // seed 2 was accepted at 8.7 m per VO unit against about 13 (issue 14),
  // and the window never recovered the 30 %. So the scale's sensitivity to
  // that bias, by re-solving with the samples shifted along each body axis,
  // must stay below init_max_scale_sigma (when set; off by default).
  if (o.init_max_scale_sigma > 0) {
    const double sigma =
        scale_sensitivity_to_accel_bias(kfs, imu_, init.scale, o.accel_bias_sigma, o.init);
    counters_.init_scale_sigma = sigma;
    if (!(sigma <= o.init_max_scale_sigma)) {
      init_scales_.clear();
      return false;
    }
  }
  init_scales_.push_back(init.scale);
  while (init_scales_.size() > static_cast<std::size_t>(o.init_agreement_attempts)) {
    init_scales_.pop_front();
  }
  if (!init_scales_agree(init_scales_, o)) return false;
  R_world_vo_ = init.R_world_vo;
  scale_ = init.scale;
  counters_.init_t = pending_.back().t;
  counters_.init_scale = init.scale;
  out.vo_to_world = std::make_pair(R_world_vo_, scale_);
  out.event = "window: visual-inertial initialisation at " + std::to_string(pending_.size()) +
              " keyframes, scale " + std::to_string(init.scale) + " m per VO unit, |g| " +
              std::to_string(init.gravity_unrefined);
  window_ = std::make_unique<KeyframeWindow>(T_body_cam_, gravity_, o);
  // The window starts with the last N keyframes, their states from the
  // initialisation; solved once with the last.
  const std::size_t first = pending_.size() > static_cast<std::size_t>(o.size)
                                ? pending_.size() - static_cast<std::size_t>(o.size)
                                : 0;
  for (std::size_t k = first; k < pending_.size(); ++k) {
    const PendingKeyframe& p = pending_[k];
    NavState s;
    s.R = R_world_vo_ * p.T_vo_body.linear();
    s.p = scale_ * (R_world_vo_ * p.T_vo_body.translation());
    s.v = R_world_vo_ * init.velocities[k];
    s.bg = init.gyro_bias;
    std::vector<KeyframeObservation> obs = p.observations;
    for (auto& ob : obs) {
      if (ob.point_world) ob.point_world = scale_ * (R_world_vo_ * *ob.point_world);
    }
    const bool last = k + 1 == pending_.size();
    const auto st = window_->add(p.t, s, obs, imu_, last);
    window_vo_.emplace_back(p.t, p.T_vo_body);
    log_keyframe(obs, st);
    if (last) {
      out.solve_ms = st.solve_ms + st.marginalise_ms;
      out.solve_cpu_ms = st.cpu.total_ms();
      ++counters_.solves;
    }
    counters_.dropped_observations += static_cast<std::size_t>(st.dropped);
  }
  while (window_vo_.size() > window_->size()) window_vo_.pop_front();
  pending_.clear();
  update_scale();
  return true;
}

void WindowFeeder::update_scale() {
  // Metres per VO unit over the window: path length of the solved
  // keyframes over that of their VO poses (the VO scale drifts slowly).
  double metric = 0, vo = 0;
  for (std::size_t k = 1; k < window_vo_.size() && k < window_->size(); ++k) {
    metric += (window_->state(k).p - window_->state(k - 1).p).norm();
    vo += (window_vo_[k].second.translation() - window_vo_[k - 1].second.translation()).norm();
  }
  if (vo > 1e-9 && metric > 0 && std::isfinite(metric / vo)) scale_ = metric / vo;
}

void WindowFeeder::add_to_window(double t, const Eigen::Isometry3d& T_vo_body,
                                 std::vector<KeyframeObservation> obs, WindowFrameOutput& out) {
  const NavState last = window_->latest();
  // The guess: the VO motion since the last keyframe at the current scale;
  // the velocity from the IMU.
  const Eigen::Isometry3d rel = last_kf_vo_.inverse() * T_vo_body;
  NavState s = last;
  s.R = last.R * rel.linear();
  s.p = last.p + last.R * (scale_ * rel.translation());
  const double dt = t - window_->latest_t();
  try {
    const auto pre = ImuPreintegration::between(imu_, window_->latest_t(), t, last.bg, last.ba,
                                                options_->window.noise);
    s.v = last.v + gravity_ * dt + last.R * pre.delta_v();
  } catch (const Error&) {
    s.v = last.v;
  }
  // Feature guesses: VO points moved into the world through the last
  // keyframe (VO world -> that keyframe's body -> world, at the scale).
  const Eigen::Isometry3d T_vo_last = last_kf_vo_;
  for (auto& ob : obs) {
    if (!ob.point_world) continue;
    const Eigen::Vector3d in_last = T_vo_last.inverse() * *ob.point_world;
    ob.point_world = last.p + last.R * (scale_ * in_last);
  }
  const auto st = window_->add(t, s, obs, imu_);
  ++counters_.solves;
  counters_.marginalised = window_->marginalised();
  counters_.dropped_observations += static_cast<std::size_t>(st.dropped);
  out.solve_ms = st.solve_ms + st.marginalise_ms;
  out.solve_cpu_ms = st.cpu.total_ms();
  window_vo_.emplace_back(t, T_vo_body);
  while (window_vo_.size() > window_->size()) window_vo_.pop_front();
  update_scale();
  log_keyframe(obs, st);
}

WindowFrameOutput WindowFeeder::after_frame(const FrameResult& r, const Odometry& vo) {
  WindowFrameOutput out;
  if (r.skipped || !r.pose_valid) return out;
  const bool tracking = r.state == TrackingState::tracking && r.motion.has_value();
  if (tracking) {
    const std::vector<TrackedFeature> now = vo.tracked_features();
    if (is_keyframe(r, now)) {
      if (window_ == nullptr) {
        pending_.push_back({r.t, r.pose, observations_of(now)});
        // A start without excitation (hovering) must not grow the list
        // forever: the initialisation uses the most recent keyframes.
        if (pending_.size() > kMaxPending) pending_.erase(pending_.begin());
        remember_keyframe(r.t, r.pose, now);
        try_initialise(out);
      } else {
        add_to_window(r.t, r.pose, observations_of(now), out);
        remember_keyframe(r.t, r.pose, now);
      }
      if (window_ != nullptr) {
        const NavState s = window_->latest();
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = s.R;
        T.translation() = s.p;
        out.pose = T;
      }
      return out;
    }
  }
  if (window_ == nullptr) return out;
  // Between keyframes: the last keyframe's state and the VO motion since.
  const NavState last = window_->latest();
  const Eigen::Isometry3d rel = last_kf_vo_.inverse() * r.pose;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = last.R * rel.linear();
  T.translation() = last.p + last.R * (scale_ * rel.translation());
  out.pose = T;
  return out;
}

}  // namespace aploop::vo
