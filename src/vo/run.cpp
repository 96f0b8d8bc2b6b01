#include "aploop/vo/run.hpp"

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "ekf_feeder.hpp"
#include "run_collector.hpp"
#include "window_feeder.hpp"

namespace aploop::vo {

std::string RunOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(odometry.validate(v.child("odometry")))
      .nested(ekf.validate(v.child("ekf")))
      .nested(window.validate(v.child("window")))
      .positive("static_window_s", static_window_s)
      .positive("initial_scale", initial_scale)
      .positive("initial_scale_log_sigma", initial_scale_log_sigma)
      .positive("first_scale_log_sigma", first_scale_log_sigma);
  return v.message();
}

RunResult run_vo(FrameSource& frames, const camera::CameraModel& camera,
                 const Eigen::Isometry3d& T_body_cam, const std::vector<ImuSample>& imu,
                 const RunOptions& options) {
  require_valid(options.validate());
  RunResult out;
  out.fused = options.use_imu && !imu.empty();
  // Three stages, each its own class: the odometry, the EKF feeding
  // (ekf_feeder.hpp) and the collection of the results (run_collector.hpp).
  Odometry vo(camera, T_body_cam, options.odometry);
  EkfFeeder feeder(imu, options);
  RunCollector collector;
  // The keyframe window (issue 14) after the odometry; the EKF's output is
  // used until the window's visual-inertial initialisation succeeds.
  std::optional<WindowFeeder> window;
  if (out.fused && options.estimator == Estimator::window) {
    window.emplace(clean_imu(imu, options.ekf), T_body_cam, options);
  }
  double last_frame_t = -1e300;
  while (auto frame = frames.next()) {
    const Stopwatch frame_watch;
    double ekf_ms = 0;
    std::optional<Eigen::Quaterniond> gyro;
    if (out.fused && frame->t > last_frame_t) {
      const Stopwatch ekf_watch;
      gyro = feeder.before_frame(frame->t, last_frame_t);
      ekf_ms += ekf_watch.elapsed_ms();
    }
    const FrameResult r = vo.process(frame->t, frame->grey, gyro);
    if (!r.skipped) last_frame_t = frame->t;
    collector.add_vo(frame->t, r);
    bool window_pose = false;
    if (window && !r.skipped) {
      const Stopwatch window_watch;
      WindowFrameOutput w = window->after_frame(r, vo);
      if (w.vo_to_world) collector.add_fused_from_vo(w.vo_to_world->first, w.vo_to_world->second);
      if (!w.event.empty()) collector.add_event(frame->t, std::move(w.event));
      if (w.pose) {
        collector.add_fused(frame->t, *w.pose, r.pose_valid);
        window_pose = true;
      }
      if (w.solve_ms) out.timer.add("window_solve", *w.solve_ms);
      if (w.solve_cpu_ms) out.timer.add("window_solve_cpu", *w.solve_cpu_ms);
      out.timer.add("window", window_watch.elapsed_ms());
    }
    const bool ekf_output = !window || !window->initialised();
    if (out.fused && ekf_output && !window_pose && feeder.ekf().initialised() && !r.skipped) {
      const Stopwatch ekf_watch;
      if (auto refused = feeder.after_frame(r)) collector.add_event(frame->t, std::move(*refused));
      collector.add_fused(frame->t, feeder.ekf().pose(), r.pose_valid);
      ekf_ms += ekf_watch.elapsed_ms();
    }
    if (out.fused) out.timer.add("ekf", ekf_ms);
    if (!r.skipped) out.timer.add("total", frame_watch.elapsed_ms());
    ++out.frames;
    if (options.progress) options.progress(out.frames, frames.total());
  }
  if (window && window->initialised()) collector.set_scale(window->scale());
  collector.finish(vo, feeder.ekf(), out);
  if (window) out.window_counters = window->counters();
  return out;
}

}  // namespace aploop::vo
