#include "aploop/vo/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/epf/image.hpp"
#include "body_motion.hpp"
#include "frame_gate.hpp"
#include "frame_history.hpp"
#include "initialiser.hpp"
#include "motion_model.hpp"
#include "track_set.hpp"

namespace aploop::vo {

std::string OdometryOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(detector.validate(v.child("detector")))
      .nested(tracker.validate(v.child("tracker")))
      .nested(init.validate(v.child("init")))
      .nested(motion.validate(v.child("motion")))
      .nested(depth.validate(v.child("depth")))
      .at_least("window", window, 2)
      .positive("max_depth_uncertainty", max_depth_uncertainty)
      .check(min_tracks >= motion.min_features, "min_tracks", min_tracks,
             ">= motion.min_features (" + std::to_string(motion.min_features) + ")")
      .at_least("max_init_frames", max_init_frames, 3)
      .positive("initial_median_depth", initial_median_depth)
      .non_negative("min_frame_stddev", min_frame_stddev)
      .non_negative("max_bad_frames", max_bad_frames);
  return v.message();
}

// Composes the stages, each its own class: FrameGate (which frames are
// used), TrackSet (features), Initialiser (segment start), MotionModel
// (prediction), FrameHistory (the poses of the window), body_motion (the
// EKF's measurement). What is left here is the order of the steps and the
// tracking step itself (window solve and depth updates).
struct Odometry::Impl {
  std::unique_ptr<camera::CameraModel> camera;
  Eigen::Isometry3d T_body_cam, T_cam_body;
  OdometryOptions options;
  FeatureDetector detector;
  FeatureTracker tracker;
  DepthFilter depth_filter;
  StageTimer timer;
  OdometryCounters counters;

  TrackingState state = TrackingState::initialising;
  FrameHistory history;
  TrackSet tracks;
  FrameGate gate;
  Initialiser initialiser;
  MotionModel motion_model;
  /// The monocular scale: the median feature depth new features start at.
  double target_median_depth;

  Impl(const camera::CameraModel& cam, const Eigen::Isometry3d& body_cam,
       const OdometryOptions& opts)
      : camera(cam.clone()),
        T_body_cam(body_cam),
        T_cam_body(body_cam.inverse()),
        options(opts),
        detector(*camera, opts.detector),
        tracker(detector.mask(), opts.tracker),
        depth_filter(opts.depth),
        tracks(*camera, detector, tracker, depth_filter, history),
        gate(options, detector.mask()),
        initialiser(*camera, options, depth_filter),
        motion_model(body_cam),
        target_median_depth(opts.initial_median_depth) {
    initialiser.start(-1, T_body_cam);
  }

  [[nodiscard]] int frame() const { return history.current; }

  // A depth good enough to join the motion solve (options.max_depth_uncertainty).
  [[nodiscard]] bool certain(const DepthEstimate& d) const {
    return d.initialised() && std::sqrt(d.variance) < options.max_depth_uncertainty * d.rho;
  }

  void start_init(const Eigen::Isometry3d& base, FrameResult& result) {
    tracks.clear();
    state = TrackingState::initialising;
    initialiser.start(frame(), base);
    history.T_world_cam[frame()] = base;
    motion_model.reset();
    result.pose_valid = true;
    result.segment_start = true;
    result.pose = base * T_cam_body;
  }

  void try_init(FrameResult& result) {
    const Initialisation init = initialiser.attempt(frame(), target_median_depth, tracks, history);
    if (init.status == Initialisation::Status::restart) {
      // Too few features survived (or no parallax in time): restart here.
      result.event = "initialisation restarted (" + std::to_string(init.tracks) + " tracks)";
      start_init(initialiser.T_world_ref(), result);
      result.pose_valid = false;  // a new reference (segment_start), not a new pose
      return;
    }
    if (init.status != Initialisation::Status::initialised) return;
    for (const auto& [f, T_world_cam] : init.between) {
      result.backfill.emplace_back(history.stamps[f], T_world_cam * T_cam_body);
    }
    state = TrackingState::tracking;
    ++counters.initialisations;
    const int ref = initialiser.reference();
    const Eigen::Isometry3d& T_world_ref = initialiser.T_world_ref();
    const Eigen::Isometry3d step = T_world_ref.inverse() * init.T_world_cam;
    // Constant-velocity model: the average motion per frame since the reference.
    const double k = 1.0 / init.frames;
    Eigen::Isometry3d per_frame = Eigen::Isometry3d::Identity();
    per_frame.linear() = so3::exp(k * so3::log(Eigen::Matrix3d(step.linear())));
    per_frame.translation() = k * step.translation();
    motion_model.observe(per_frame, (history.stamps[frame()] - history.stamps[ref]) * k);
    result.pose_valid = true;
    result.pose = init.T_world_cam * T_cam_body;
    result.motion = body_motion(T_body_cam, T_cam_body, T_world_ref, init.T_world_cam,
                                init.covariance, history.stamps[ref], history.stamps[frame()]);
    result.solved = init.used_features;
    result.rms_px = init.rms_px;
    result.event = "initialised after " + std::to_string(init.frames) + " frames (" +
                   std::to_string(init.inliers) + " inliers, parallax " +
                   std::to_string(init.parallax_deg).substr(0, 4) + " deg)";
  }

  void lose(const std::string& why, const Eigen::Isometry3d& guess, FrameResult& result) {
    ++counters.losses;
    result.event = "tracking lost: " + why + "; re-initialising";
    start_init(guess, result);
    // The guess is not a measurement: only the segment start is reported.
    result.pose_valid = false;
  }

  void track_pose(const std::optional<Eigen::Quaterniond>& gyro, FrameResult& result) {
    const int cur = frame();
    const Eigen::Isometry3d& prev = history.T_world_cam[cur - 1];
    const double dt = history.stamps[cur] - history.stamps[cur - 1];
    const Eigen::Isometry3d predicted = motion_model.predict(prev, dt, gyro);
    std::vector<Track>& live = tracks.tracks();
    std::vector<WindowFeature> features;
    std::vector<int> index;
    features.reserve(live.size());
    for (int i = 0; i < static_cast<int>(live.size()); ++i) {
      const Track& t = live[i];
      // Features need three frames and a first depth (triangulated with
      // enough parallax): a guessed depth would only slow the solve down.
      if (t.seen < 3 || !certain(t.depth)) continue;
      WindowFeature f;
      f.T_world_anchor = history.T_world_cam[t.anchor];
      f.anchor_bearing = t.anchor_bearing;
      for (const auto& o : t.obs) {
        if (o.frame == t.anchor) continue;
        f.observations.push_back(
            {o.frame == cur ? nullptr : &history.T_world_cam[o.frame], o.pixel});
      }
      f.inverse_depth = t.depth.rho;
      features.push_back(std::move(f));
      index.push_back(i);
    }
    MotionDepthResult solved;
    {
      ScopedStage stage(timer, "motion");
      solved = solve_motion_depth(*camera, predicted, features, options.motion);
    }
    int inliers = 0;
    for (char c : solved.inlier) inliers += c;
    if (!solved.ok || inliers < options.min_tracks) {
      ++counters.failed_solves;
      lose(solved.ok ? std::to_string(inliers) + " inlier features of " +
                           std::to_string(solved.used_features) + " (rms " +
                           std::to_string(solved.final_rms_px) + " px)"
                     : solved.failure,
           predicted, result);
      return;
    }
    history.T_world_cam[cur] = solved.T_world_cam;
    ScopedStage stage(timer, "depth");
    std::vector<char> drop(live.size(), 0);
    std::vector<char> solved_track(live.size(), 0);
    std::vector<double> depths;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const int i = index[k];
      solved_track[i] = 1;
      if (!solved.inlier[k]) {
        drop[i] = 1;
        continue;
      }
      const auto outcome =
          depth_filter.fuse(live[i].depth, solved.inverse_depth[k],
                            solved.inverse_depth_variance[k] * options.depth.window_correlation);
      if (outcome == DepthUpdate::outlier)
        drop[i] = 1;
      else
        depths.push_back(1.0 / live[i].depth.rho);
    }
    for (std::size_t i = 0; i < live.size(); ++i) {
      Track& t = live[i];
      if (solved_track[i] || t.seen < 2 || certain(t.depth)) continue;
      // Young features: triangulate anchor vs. now with the solved pose.
      if (const auto tri = depth_filter.triangulate(history.T_world_cam[t.anchor], t.anchor_bearing,
                                                    solved.T_world_cam, t.bearing)) {
        if (depth_filter.fuse(t.depth, tri->rho, tri->variance) == DepthUpdate::outlier) {
          drop[i] = 1;
        }
      }
    }
    tracks.remove(drop);
    if (!depths.empty()) target_median_depth = median(depths);
    motion_model.observe(prev.inverse() * solved.T_world_cam, dt);
    result.pose_valid = true;
    result.pose = solved.T_world_cam * T_cam_body;
    result.motion = body_motion(T_body_cam, T_cam_body, prev, solved.T_world_cam, solved.covariance,
                                history.stamps[cur - 1], history.stamps[cur]);
    result.solved = inliers;
    result.rms_px = solved.final_rms_px;
  }

  FrameResult process(double t, const cv::Mat& grey_in,
                      const std::optional<Eigen::Quaterniond>& gyro_in) {
    require(grey_in.type() == CV_8UC1 && grey_in.cols == camera->width() &&
                grey_in.rows == camera->height(),
            [&] {
              return "vo: frame at t=" + std::to_string(t) + " is not an 8-bit grey " +
                     std::to_string(camera->width()) + "x" + std::to_string(camera->height()) +
                     " image";
            });
    FrameResult result;
    result.t = t;
    result.state = state;
    if (!gate.stamp_ok(t)) {
      ++counters.skipped_stamp;
      result.skipped = true;
      result.event = "frame skipped: stamp not after the previous frame";
      return result;
    }
    ScopedStage total(timer, "total");
    const Admission admitted = gate.admit(t, grey_in, gyro_in);
    if (!admitted.usable) {
      ++counters.skipped_image;
      result.skipped = true;
      result.event = "frame skipped: black, saturated or featureless";
      if (admitted.blackout && state == TrackingState::tracking) {
        result.event +=
            "; tracking lost after " + std::to_string(admitted.bad_frames) + " such frames";
        ++counters.losses;
        tracks.clear();
        tracks.forget_previous();
      }
      return result;
    }
    const std::optional<Eigen::Quaterniond>& gyro = admitted.gyro;
    const bool long_gap = admitted.long_gap;
    ++counters.frames;
    history.push(t, initialiser.T_world_ref());

    cv::Mat grey = grey_in;
    if (options.denoise) {
      ScopedStage stage(timer, "epf");
      grey = epf::denoise_image(grey_in, options.epf);
    }
    {
      ScopedStage stage(timer, "flow");
      Pyramid pyramid = tracker.build(grey);
      if (long_gap) {
        tracks.clear();
      } else {
        tracks.track(pyramid, motion_model.predicted_rotation(gyro), frame(),
                     state == TrackingState::tracking, frame() - options.window + 1);
      }
      result.tracked = static_cast<int>(tracks.size());
      tracks.set_previous(std::move(pyramid));
    }

    if (frame() == 0 || long_gap) {
      start_init(history.T_world_cam[frame()], result);
      // After a blackout the old pose is only a guess for the new segment.
      if (long_gap) result.pose_valid = false;
    } else if (state == TrackingState::initialising) {
      try_init(result);
    } else {
      track_pose(gyro, result);
    }
    {
      ScopedStage stage(timer, "features");
      // New features: all over at an initialisation reference, else where
      // tracks were lost. During initialisation every feature must share the
      // reference frame as anchor, so none are added in between.
      if (state == TrackingState::tracking || frame() == initialiser.reference()) {
        result.new_features = tracks.add(grey, frame(), 1.0 / target_median_depth);
      }
    }
    result.state = state;
    result.tracks = static_cast<int>(tracks.size());
    return result;
  }
};

Odometry::Odometry(const camera::CameraModel& camera, const Eigen::Isometry3d& T_body_cam,
                   const OdometryOptions& options) {
  require_valid(options.validate());
  impl_ = std::make_unique<Impl>(camera, T_body_cam, options);
}

Odometry::~Odometry() = default;

FrameResult Odometry::process(double t, const cv::Mat& grey,
                              const std::optional<Eigen::Quaterniond>& gyro_rotation) {
  return impl_->process(t, grey, gyro_rotation);
}

const StageTimer& Odometry::timer() const { return impl_->timer; }
const OdometryCounters& Odometry::counters() const { return impl_->counters; }

PointCloud Odometry::map_points() const { return impl_->tracks.map_points(); }

std::vector<TrackedFeature> Odometry::tracked_features() const {
  std::vector<TrackedFeature> out;
  const auto& history = impl_->history.T_world_cam;
  for (const Track& t : impl_->tracks.tracks()) {
    TrackedFeature f;
    f.track_id = t.id;
    f.pixel = t.pixel;
    f.bearing = t.bearing;
    const auto anchor = static_cast<std::size_t>(t.anchor);
    if (t.depth.initialised() && t.depth.rho > 0 && anchor < history.size()) {
      f.has_depth = true;
      f.converged = impl_->depth_filter.converged(t.depth);
      f.position = history[anchor] * (t.anchor_bearing / t.depth.rho);
      f.depth_sigma = std::sqrt(t.depth.variance) / (t.depth.rho * t.depth.rho);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace aploop::vo
