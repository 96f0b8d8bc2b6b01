#include "aploop/vo/run.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/vo/imu_integration.hpp"

namespace aploop::vo {

std::string RunOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(odometry.validate(v.child("odometry")))
      .nested(ekf.validate(v.child("ekf")))
      .positive("static_window_s", static_window_s)
      .positive("initial_scale", initial_scale)
      .positive("initial_scale_log_sigma", initial_scale_log_sigma)
      .positive("first_scale_log_sigma", first_scale_log_sigma);
  return v.message();
}

namespace {

// Poses may arrive out of order (an initialisation reports the frames it
// skipped); keep the latest estimate per stamp, in time order.
eval::Trajectory to_trajectory(const std::map<double, Eigen::Isometry3d>& poses) {
  eval::Trajectory t;
  for (const auto& [stamp, pose] : poses) {
    t.stamps.push_back(stamp);
    t.poses.push_back(pose);
  }
  return t;
}

}  // namespace

RunResult run_vo(FrameSource& frames, const camera::CameraModel& camera,
                 const Eigen::Isometry3d& T_body_cam, const std::vector<ImuSample>& imu,
                 const RunOptions& options) {
  require_valid(options.validate());
  RunResult out;
  out.fused = options.use_imu && !imu.empty();
  Odometry vo(camera, T_body_cam, options.odometry);
  Ekf ekf(options.ekf);
  // The gyro prior integrates the samples the EKF would accept: a single
  // spike would otherwise turn the prediction (and the tracking) around.
  std::vector<ImuSample> clean;
  clean.reserve(imu.size());
  for (const auto& s : imu) {
    if (!s.gyro.allFinite() || !s.accel.allFinite() || !std::isfinite(s.t)) continue;
    if (s.gyro.norm() > options.ekf.max_gyro || s.accel.norm() > options.ekf.max_accel) continue;
    if (!clean.empty() && s.t <= clean.back().t) continue;
    clean.push_back(s);
  }
  std::map<double, Eigen::Isometry3d> vo_poses, fused_poses;
  std::size_t next_imu = 0;
  double last_frame_t = -1e300;
  bool first_segment = true;
  bool awaiting_first_motion = true;
  // Where the current VO segment sits in the EKF world (for the point cloud).
  std::optional<Eigen::Isometry3d> last_vo_pose, last_fused_pose;

  while (auto frame = frames.next()) {
    const Stopwatch frame_watch;
    double ekf_ms = 0;
    std::optional<Eigen::Quaterniond> gyro;
    const bool new_stamp = frame->t > last_frame_t;
    if (out.fused && new_stamp) {
      const Stopwatch ekf_watch;
      if (!ekf.initialised()) {
        // At rest at the start: attitude from gravity, position and velocity 0.
        std::vector<ImuSample> still;
        for (const auto& s : clean) {
          if (std::abs(s.t - frame->t) <= options.static_window_s) still.push_back(s);
        }
        if (!still.empty()) {
          const auto align = align_static(still);
          EkfInitialSigmas sigmas;
          sigmas.log_scale = options.initial_scale_log_sigma;
          ekf.initialise(frame->t, align.q_world_body, Eigen::Vector3d::Zero(),
                         Eigen::Vector3d::Zero(), options.initial_scale, sigmas, align.gyro_bias);
        }
        while (next_imu < imu.size() && imu[next_imu].t <= frame->t) ++next_imu;
      } else {
        while (next_imu < imu.size() && imu[next_imu].t <= frame->t) ekf.propagate(imu[next_imu++]);
        ekf.propagate_to(frame->t);
        if (options.gyro_prior && last_frame_t > -1e300) {
          gyro = integrate_rotation(clean, last_frame_t, frame->t, ekf.gyro_bias());
        }
      }
      ekf_ms += ekf_watch.elapsed_ms();
    }
    const FrameResult r = vo.process(frame->t, frame->grey, gyro);
    if (!r.skipped) last_frame_t = frame->t;
    if (!r.event.empty()) out.events.push_back({frame->t, r.event});
    for (const auto& [t, pose] : r.backfill) vo_poses[t] = pose;
    if (r.pose_valid) {
      vo_poses[frame->t] = r.pose;
      last_vo_pose = r.pose;
    }
    if (out.fused && ekf.initialised() && !r.skipped) {
      const Stopwatch ekf_watch;
      if (r.segment_start) {
        // A new VO reference: its motions are measured from this frame, with
        // a new arbitrary scale after a re-initialisation.
        ekf.reclone();
        if (!first_segment) ekf.reset_scale(ekf.scale(), 0.5);
        first_segment = false;
      } else if (r.motion) {
        if (awaiting_first_motion) {
          // The first VO motion after the start at rest: the IMU-only
          // displacement over the initialisation gives a first scale, much
          // closer than the prior (the VO unit is the median scene depth).
          const double vo_len = r.motion->translation.norm();
          const double imu_len = (ekf.state().p - ekf.state().p_clone).norm();
          if (vo_len > 0 && imu_len > 0 && std::isfinite(imu_len / vo_len)) {
            ekf.reset_scale(imu_len / vo_len, options.first_scale_log_sigma);
          }
          awaiting_first_motion = false;
        }
        const auto u = ekf.update(*r.motion);
        if (!u.accepted && u.reason != VoStatus::kGated) {
          out.events.push_back(
              {frame->t, std::string("EKF refused the VO motion: ") + to_string(u.reason)});
        }
      }
      fused_poses[frame->t] = ekf.pose();
      if (r.pose_valid) last_fused_pose = ekf.pose();
      ekf_ms += ekf_watch.elapsed_ms();
    }
    if (out.fused) out.timer.add("ekf", ekf_ms);
    if (!r.skipped) out.timer.add("total", frame_watch.elapsed_ms());
    ++out.frames;
    if (options.progress) options.progress(out.frames, frames.total());
  }

  for (const std::string stage : {"features", "flow", "motion", "depth", "epf"}) {
    for (double ms : vo.timer().samples(stage)) out.timer.add(stage, ms);
  }
  out.counters = vo.counters();
  out.vo_trajectory = to_trajectory(vo_poses);
  out.cloud = vo.map_points();
  if (out.fused) {
    out.trajectory = to_trajectory(fused_poses);
    out.ekf_counters = ekf.counters();
    out.final_scale = ekf.scale();
    // Points into the EKF world: the similarity that maps the last VO pose
    // onto the last fused pose, with the estimated scale.
    if (last_vo_pose && last_fused_pose) {
      const double s = ekf.scale();
      const Eigen::Matrix3d r = last_fused_pose->linear() * last_vo_pose->linear().transpose();
      for (auto& p : out.cloud.points) {
        p.position =
            r * (s * (p.position - last_vo_pose->translation())) + last_fused_pose->translation();
        p.depth_sigma = static_cast<float>(p.depth_sigma * s);
      }
    }
  } else {
    out.trajectory = out.vo_trajectory;
  }
  return out;
}

}  // namespace aploop::vo
