#include "aploop/vo/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/epf/image.hpp"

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

namespace {

struct Observation {
  int frame = 0;
  Eigen::Vector2d pixel;
};

struct Track {
  int id = 0;
  int anchor = 0;  ///< Frame index of the first observation.
  Eigen::Vector3d anchor_bearing;
  std::uint8_t grey = 0;
  std::vector<Observation> obs;  ///< After the anchor, pruned to the window.
  int seen = 1;                  ///< Frames tracked in, anchor included.
  DepthEstimate depth;
  Eigen::Vector2d pixel;    ///< Latest.
  Eigen::Vector3d bearing;  ///< Latest, unit, camera frame.
};

Eigen::Isometry3d make_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation;
  T.translation() = translation;
  return T;
}

}  // namespace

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
  std::vector<Eigen::Isometry3d> poses;  ///< T_world_cam per used frame.
  std::vector<double> stamps;
  int frame = -1;
  double last_t = -std::numeric_limits<double>::infinity();
  Pyramid prev_pyramid;
  std::vector<Track> tracks;
  int next_id = 0;
  std::vector<CloudPoint> retired;

  // Initialisation.
  int init_ref = -1;
  Eigen::Isometry3d init_base;  ///< T_world_cam of the reference frame.
  double target_median_depth;
  // Motion model: camera motion of the last frame and its duration.
  Eigen::Isometry3d last_rel = Eigen::Isometry3d::Identity();  ///< T_cprev_ccur.
  double last_dt = 0;
  bool have_velocity = false;
  int bad_frames = 0;
  Eigen::Quaterniond pending_gyro = Eigen::Quaterniond::Identity();
  bool pending_gyro_valid = true;

  Impl(const camera::CameraModel& cam, const Eigen::Isometry3d& body_cam,
       const OdometryOptions& opts)
      : camera(cam.clone()),
        T_body_cam(body_cam),
        T_cam_body(body_cam.inverse()),
        options(opts),
        detector(*camera, opts.detector),
        tracker(detector.mask(), opts.tracker),
        depth_filter(opts.depth),
        init_base(T_body_cam),
        target_median_depth(opts.initial_median_depth) {}

  [[nodiscard]] CloudPoint cloud_point(const Track& t) const {
    CloudPoint p;
    p.position = poses[t.anchor] * (t.anchor_bearing / t.depth.rho);
    p.depth_sigma = static_cast<float>(std::sqrt(t.depth.variance) / (t.depth.rho * t.depth.rho));
    p.rgb = {t.grey, t.grey, t.grey};
    p.track_id = t.id;
    p.observations = static_cast<std::uint32_t>(t.seen);
    return p;
  }

  void retire(const Track& t) {
    if (depth_filter.converged(t.depth)) retired.push_back(cloud_point(t));
  }

  void clear_tracks() {
    for (const auto& t : tracks) retire(t);
    tracks.clear();
  }

  // A depth good enough to join the motion solve (options.max_depth_uncertainty).
  [[nodiscard]] bool certain(const DepthEstimate& d) const {
    return d.initialised() && std::sqrt(d.variance) < options.max_depth_uncertainty * d.rho;
  }

  [[nodiscard]] bool usable(const cv::Mat& grey) const {
    cv::Scalar mean, stddev;
    cv::meanStdDev(grey, mean, stddev, detector.mask());
    return stddev[0] >= options.min_frame_stddev && mean[0] >= 8 && mean[0] <= 247;
  }

  // Rotation camera_prev <- camera_cur expected for this frame.
  [[nodiscard]] Eigen::Matrix3d predicted_rotation(
      const std::optional<Eigen::Quaterniond>& gyro) const {
    if (gyro) return T_cam_body.linear() * gyro->toRotationMatrix() * T_body_cam.linear();
    if (have_velocity) return last_rel.linear();
    return Eigen::Matrix3d::Identity();
  }

  void track_features(const Pyramid& pyramid, const Eigen::Matrix3d& r_prev_cur) {
    if (prev_pyramid.empty() || tracks.empty()) {
      clear_tracks();
      return;
    }
    std::vector<cv::Point2f> from, to;
    from.reserve(tracks.size());
    to.reserve(tracks.size());
    for (const auto& t : tracks) {
      from.emplace_back(static_cast<float>(t.pixel.x()), static_cast<float>(t.pixel.y()));
      const auto pr = camera->project(r_prev_cur.transpose() * t.bearing);
      to.push_back(
          pr.valid ? cv::Point2f(static_cast<float>(pr.pixel.x()), static_cast<float>(pr.pixel.y()))
                   : from.back());
    }
    const auto keep = tracker.track(prev_pyramid, pyramid, from, to);
    std::vector<Track> kept;
    kept.reserve(tracks.size());
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      Track& t = tracks[i];
      const Eigen::Vector2d px(to[i].x, to[i].y);
      const auto b = keep[i] ? camera->unproject(px) : camera::Bearing{};
      if (!b.valid) {
        retire(t);
        continue;
      }
      t.pixel = px;
      t.bearing = b.bearing;
      t.obs.push_back({frame, px});
      ++t.seen;
      // Only the window's observations are used once tracking (during the
      // initialisation all are kept, to solve the frames in between).
      const int oldest = frame - options.window + 1;
      if (state == TrackingState::tracking && !t.obs.empty() && t.obs.front().frame < oldest) {
        t.obs.erase(std::remove_if(t.obs.begin(), t.obs.end(),
                                   [&](const Observation& o) { return o.frame < oldest; }),
                    t.obs.end());
      }
      kept.push_back(std::move(t));
    }
    tracks = std::move(kept);
  }

  int add_features(const cv::Mat& grey, double rho_guess) {
    std::vector<cv::Point2f> existing;
    existing.reserve(tracks.size());
    for (const auto& t : tracks) {
      existing.emplace_back(static_cast<float>(t.pixel.x()), static_cast<float>(t.pixel.y()));
    }
    int added = 0;
    for (const auto& p : detector.detect(grey, existing)) {
      const Eigen::Vector2d px(p.x, p.y);
      const auto b = camera->unproject(px);
      if (!b.valid) continue;
      Track t;
      t.id = next_id++;
      t.anchor = frame;
      t.anchor_bearing = b.bearing;
      t.grey = grey.at<std::uint8_t>(static_cast<int>(std::lround(p.y)),
                                     static_cast<int>(std::lround(p.x)));
      t.pixel = px;
      t.bearing = b.bearing;
      t.depth.rho = rho_guess;
      tracks.push_back(std::move(t));
      ++added;
    }
    return added;
  }

  void start_init(const Eigen::Isometry3d& base, FrameResult& result) {
    clear_tracks();
    state = TrackingState::initialising;
    init_ref = frame;
    init_base = base;
    poses[frame] = base;
    have_velocity = false;
    result.pose_valid = true;
    result.segment_start = true;
    result.pose = base * T_cam_body;
  }

  void try_init(FrameResult& result) {
    const int since = frame - init_ref;
    if (static_cast<int>(tracks.size()) < options.init.min_inliers ||
        since > options.max_init_frames) {
      // Too few features survived (or no parallax in time): restart here.
      result.event = "initialisation restarted (" + std::to_string(tracks.size()) + " tracks)";
      start_init(init_base, result);
      result.pose_valid = false;  // a new reference (segment_start), not a new pose
      return;
    }
    if (since < 3) return;
    std::vector<Eigen::Vector3d> first, second;
    first.reserve(tracks.size());
    second.reserve(tracks.size());
    std::vector<double> angles;
    angles.reserve(tracks.size());
    for (const auto& t : tracks) {
      first.push_back(t.anchor_bearing);
      second.push_back(t.bearing);
      angles.push_back(std::acos(std::clamp(t.anchor_bearing.dot(t.bearing), -1.0, 1.0)));
    }
    // The RANSAC is costly (hundreds of five-point solves and a non-linear
    // refinement); skip it while the raw bearing change (rotation included,
    // so an upper bound of the parallax) is too small, e.g. while hovering.
    if (median(angles) * 180.0 / std::numbers::pi < options.init.min_parallax_deg) return;
    const auto tv = solve_two_view(first, second, options.init);
    if (!tv.ok) return;
    std::vector<double> depths;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (tv.inlier[i]) depths.push_back(tv.depth[i]);
    }
    const double s = target_median_depth / median(depths);
    const Eigen::Isometry3d rel =
        make_pose(tv.T_first_second.linear(), tv.T_first_second.translation() * s);
    // The motion since the reference with its covariance, depths held; the
    // frames in between are solved the same way for the trajectory.
    MotionDepthOptions motion = options.motion;
    motion.optimise_depths = false;
    const auto solve_frame = [&](int f, const Eigen::Isometry3d& guess) {
      std::vector<WindowFeature> features;
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        if (!tv.inlier[i]) continue;
        const Track& t = tracks[i];
        const auto o = std::find_if(t.obs.begin(), t.obs.end(),
                                    [&](const Observation& x) { return x.frame == f; });
        if (o == t.obs.end()) continue;
        WindowFeature wf;
        wf.T_world_anchor = init_base;
        wf.anchor_bearing = t.anchor_bearing;
        wf.observations.push_back({nullptr, o->pixel});
        wf.inverse_depth = 1.0 / (s * tv.depth[i]);
        features.push_back(std::move(wf));
      }
      return solve_motion_depth(*camera, guess, features, motion);
    };
    const auto solved = solve_frame(frame, init_base * rel);
    if (!solved.ok) return;  // keep initialising
    poses[frame] = solved.T_world_cam;
    for (int f = init_ref + 1; f < frame; ++f) {
      // Start from the interpolation between the reference and now.
      const double a = static_cast<double>(f - init_ref) / since;
      const Eigen::Isometry3d guess =
          init_base *
          make_pose(so3::exp(a * so3::log(Eigen::Matrix3d(rel.linear()))), a * rel.translation());
      const auto mid = solve_frame(f, guess);
      if (!mid.ok) continue;
      poses[f] = mid.T_world_cam;
      result.backfill.emplace_back(stamps[f], mid.T_world_cam * T_cam_body);
    }
    // Keep the inliers with their triangulated depths; the intermediate
    // frames' observations go (they are outside the window from now on).
    std::vector<Track> kept;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (!tv.inlier[i]) continue;
      Track t = std::move(tracks[i]);
      t.obs.erase(std::remove_if(t.obs.begin(), t.obs.end(),
                                 [&](const Observation& o) { return o.frame != frame; }),
                  t.obs.end());
      t.seen = 2;
      const auto tri =
          depth_filter.triangulate(init_base, t.anchor_bearing, solved.T_world_cam, t.bearing);
      const double rho = 1.0 / (s * tv.depth[i]);
      depth_filter.fuse(t.depth, rho, tri ? tri->variance : rho * rho);
      kept.push_back(std::move(t));
    }
    tracks = std::move(kept);
    state = TrackingState::tracking;
    ++counters.initialisations;
    const Eigen::Isometry3d step = init_base.inverse() * solved.T_world_cam;
    // Constant-velocity model: the average motion per frame since the reference.
    const double k = 1.0 / since;
    last_rel =
        make_pose(so3::exp(k * so3::log(Eigen::Matrix3d(step.linear()))), k * step.translation());
    last_dt = (stamps[frame] - stamps[init_ref]) * k;
    have_velocity = true;
    result.pose_valid = true;
    result.pose = solved.T_world_cam * T_cam_body;
    result.motion = body_motion(init_base, solved.T_world_cam, solved.covariance, stamps[init_ref]);
    result.solved = solved.used_features;
    result.rms_px = solved.final_rms_px;
    result.event = "initialised after " + std::to_string(since) + " frames (" +
                   std::to_string(tv.inliers) + " inliers, parallax " +
                   std::to_string(tv.median_parallax_deg).substr(0, 4) + " deg)";
  }

  // The body motion prev -> cur for the EKF, with the covariance of the
  // current camera pose ([dt world; w right]) mapped through the Jacobian of
  // T_b_prev_b_cur = T_body_cam * (T_w_cprev^-1 * T_w_ccur) * T_cam_body.
  [[nodiscard]] VoMotion body_motion(const Eigen::Isometry3d& prev, const Eigen::Isometry3d& cur,
                                     const Eigen::Matrix<double, 6, 6>& covariance,
                                     double t_prev) const {
    const Eigen::Isometry3d rel_c = prev.inverse() * cur;
    const Eigen::Isometry3d rel_b = T_body_cam * rel_c * T_cam_body;
    Eigen::Matrix<double, 6, 6> jac = Eigen::Matrix<double, 6, 6>::Zero();
    jac.topLeftCorner<3, 3>() = T_body_cam.linear() * prev.linear().transpose();
    jac.topRightCorner<3, 3>() =
        rel_b.linear() * so3::hat(T_body_cam.translation()) * T_body_cam.linear();
    jac.bottomRightCorner<3, 3>() = T_body_cam.linear();
    VoMotion m;
    m.t_prev = t_prev;
    m.t = stamps[frame];
    m.rotation = Eigen::Quaterniond(rel_b.linear()).normalized();
    m.translation = rel_b.translation();
    m.covariance = jac * covariance * jac.transpose();
    return m;
  }

  void lose(const std::string& why, const Eigen::Isometry3d& guess, FrameResult& result) {
    ++counters.losses;
    result.event = "tracking lost: " + why + "; re-initialising";
    start_init(guess, result);
    // The guess is not a measurement: only the segment start is reported.
    result.pose_valid = false;
  }

  void track_pose(const std::optional<Eigen::Quaterniond>& gyro, FrameResult& result) {
    const Eigen::Isometry3d& prev = poses[frame - 1];
    const double dt = stamps[frame] - stamps[frame - 1];
    Eigen::Isometry3d rel_pred = Eigen::Isometry3d::Identity();
    rel_pred.linear() = predicted_rotation(gyro);
    if (have_velocity && last_dt > 0) {
      rel_pred.translation() = last_rel.translation() * std::min(dt / last_dt, 5.0);
    }
    const Eigen::Isometry3d predicted = prev * rel_pred;
    std::vector<WindowFeature> features;
    std::vector<int> index;
    features.reserve(tracks.size());
    for (int i = 0; i < static_cast<int>(tracks.size()); ++i) {
      const Track& t = tracks[i];
      // Features need three frames and a first depth (triangulated with
      // enough parallax): a guessed depth would only slow the solve down.
      if (t.seen < 3 || !certain(t.depth)) continue;
      WindowFeature f;
      f.T_world_anchor = poses[t.anchor];
      f.anchor_bearing = t.anchor_bearing;
      for (const auto& o : t.obs) {
        if (o.frame == t.anchor) continue;
        f.observations.push_back({o.frame == frame ? nullptr : &poses[o.frame], o.pixel});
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
    poses[frame] = solved.T_world_cam;
    ScopedStage stage(timer, "depth");
    std::vector<char> drop(tracks.size(), 0);
    std::vector<char> solved_track(tracks.size(), 0);
    std::vector<double> depths;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const int i = index[k];
      solved_track[i] = 1;
      if (!solved.inlier[k]) {
        drop[i] = 1;
        continue;
      }
      const auto outcome =
          depth_filter.fuse(tracks[i].depth, solved.inverse_depth[k],
                            solved.inverse_depth_variance[k] * options.depth.window_correlation);
      if (outcome == DepthUpdate::outlier)
        drop[i] = 1;
      else
        depths.push_back(1.0 / tracks[i].depth.rho);
    }
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      Track& t = tracks[i];
      if (solved_track[i] || t.seen < 2 || certain(t.depth)) continue;
      // Young features: triangulate anchor vs. now with the solved pose.
      if (const auto tri = depth_filter.triangulate(poses[t.anchor], t.anchor_bearing,
                                                    solved.T_world_cam, t.bearing)) {
        if (depth_filter.fuse(t.depth, tri->rho, tri->variance) == DepthUpdate::outlier) {
          drop[i] = 1;
        }
      }
    }
    std::vector<Track> kept;
    kept.reserve(tracks.size());
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (drop[i]) continue;
      kept.push_back(std::move(tracks[i]));
    }
    tracks = std::move(kept);
    if (!depths.empty()) target_median_depth = median(depths);
    const Eigen::Isometry3d step = prev.inverse() * solved.T_world_cam;
    last_rel = step;
    last_dt = dt;
    have_velocity = true;
    result.pose_valid = true;
    result.pose = solved.T_world_cam * T_cam_body;
    result.motion = body_motion(prev, solved.T_world_cam, solved.covariance, stamps[frame - 1]);
    result.solved = inliers;
    result.rms_px = solved.final_rms_px;
  }

  FrameResult process(double t, const cv::Mat& grey_in,
                      const std::optional<Eigen::Quaterniond>& gyro_in) {
    require(grey_in.type() == CV_8UC1 && grey_in.cols == camera->width() &&
                grey_in.rows == camera->height(),
            "vo: frame at t=" + std::to_string(t) + " is not an 8-bit grey " +
                std::to_string(camera->width()) + "x" + std::to_string(camera->height()) +
                " image");
    FrameResult result;
    result.t = t;
    result.state = state;
    if (!(t > last_t) || !std::isfinite(t)) {
      ++counters.skipped_stamp;
      result.skipped = true;
      result.event = "frame skipped: stamp not after the previous frame";
      return result;
    }
    // The rotation since the last used frame, across skipped frames too.
    Eigen::Quaterniond gyro_total = pending_gyro;
    if (gyro_in)
      gyro_total = gyro_total * *gyro_in;
    else
      pending_gyro_valid = false;
    ScopedStage total(timer, "total");
    if (!usable(grey_in)) {
      ++counters.skipped_image;
      result.skipped = true;
      pending_gyro = gyro_total;
      result.event = "frame skipped: black, saturated or featureless";
      if (++bad_frames == options.max_bad_frames + 1 && state == TrackingState::tracking) {
        result.event += "; tracking lost after " + std::to_string(bad_frames) + " such frames";
        ++counters.losses;
        clear_tracks();
        prev_pyramid = {};
      }
      return result;
    }
    std::optional<Eigen::Quaterniond> gyro;
    if (pending_gyro_valid) gyro = gyro_total;
    pending_gyro = Eigen::Quaterniond::Identity();
    pending_gyro_valid = true;
    const bool long_gap = bad_frames > options.max_bad_frames;
    bad_frames = 0;
    last_t = t;
    ++counters.frames;
    ++frame;
    stamps.push_back(t);
    poses.push_back(frame > 0 ? poses[frame - 1] : init_base);

    cv::Mat grey = grey_in;
    if (options.denoise) {
      ScopedStage stage(timer, "epf");
      grey = epf::denoise_image(grey_in, options.epf);
    }
    Pyramid pyramid;
    {
      ScopedStage stage(timer, "flow");
      pyramid = tracker.build(grey);
      if (long_gap) {
        clear_tracks();
      } else {
        track_features(pyramid, predicted_rotation(gyro));
      }
      result.tracked = static_cast<int>(tracks.size());
    }
    prev_pyramid = pyramid;

    if (frame == 0 || long_gap) {
      start_init(poses[frame], result);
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
      if (state == TrackingState::tracking || frame == init_ref) {
        result.new_features = add_features(grey, 1.0 / target_median_depth);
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

PointCloud Odometry::map_points() const {
  PointCloud cloud;
  cloud.colour = PointColour::grey;
  cloud.points = impl_->retired;
  for (const auto& t : impl_->tracks) {
    if (impl_->depth_filter.converged(t.depth)) cloud.points.push_back(impl_->cloud_point(t));
  }
  return cloud;
}

}  // namespace aploop::vo
