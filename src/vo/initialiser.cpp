#include "initialiser.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "aploop/core/lie.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/vo/motion_depth.hpp"
#include "aploop/vo/two_view_init.hpp"

namespace aploop::vo {
namespace {

Eigen::Isometry3d make_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

}  // namespace

Initialisation Initialiser::attempt(int frame, double median_depth, TrackSet& track_set,
                                    FrameHistory& history) {
  Initialisation out;
  std::vector<Track>& tracks = track_set.tracks();
  const int since = frame - reference_;
  out.frames = since;
  out.tracks = tracks.size();
  if (static_cast<int>(tracks.size()) < options_->init.min_inliers ||
      since > options_->max_init_frames) {
    out.status = Initialisation::Status::restart;
    return out;
  }
  if (since < 3) return out;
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
  if (median(angles) * 180.0 / std::numbers::pi < options_->init.min_parallax_deg) return out;
  const auto tv = solve_two_view(first, second, options_->init);
  if (!tv.ok) return out;
  std::vector<double> depths;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (tv.inlier[i]) depths.push_back(tv.depth[i]);
  }
  const double s = median_depth / median(depths);
  const Eigen::Isometry3d rel =
      make_pose(tv.T_first_second.linear(), tv.T_first_second.translation() * s);
  // The motion since the reference with its covariance, depths held; the
  // frames in between are solved the same way for the trajectory.
  MotionDepthOptions motion = options_->motion;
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
      wf.T_world_anchor = T_world_ref_;
      wf.anchor_bearing = t.anchor_bearing;
      wf.observations.push_back({nullptr, o->pixel});
      wf.inverse_depth = 1.0 / (s * tv.depth[i]);
      features.push_back(std::move(wf));
    }
    return solve_motion_depth(*camera_, guess, features, motion);
  };
  const auto solved = solve_frame(frame, T_world_ref_ * rel);
  if (!solved.ok) return out;  // keep initialising
  history.T_world_cam[frame] = solved.T_world_cam;
  for (int f = reference_ + 1; f < frame; ++f) {
    // Start from the interpolation between the reference and now.
    const double a = static_cast<double>(f - reference_) / since;
    const Eigen::Isometry3d guess =
        T_world_ref_ *
        make_pose(so3::exp(a * so3::log(Eigen::Matrix3d(rel.linear()))), a * rel.translation());
    const auto mid = solve_frame(f, guess);
    if (!mid.ok) continue;
    history.T_world_cam[f] = mid.T_world_cam;
    out.between.emplace_back(f, mid.T_world_cam);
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
        depth_filter_->triangulate(T_world_ref_, t.anchor_bearing, solved.T_world_cam, t.bearing);
    const double rho = 1.0 / (s * tv.depth[i]);
    depth_filter_->fuse(t.depth, rho, tri ? tri->variance : rho * rho);
    kept.push_back(std::move(t));
  }
  track_set.replace(std::move(kept));
  out.status = Initialisation::Status::initialised;
  out.T_world_cam = solved.T_world_cam;
  out.covariance = solved.covariance;
  out.used_features = solved.used_features;
  out.rms_px = solved.final_rms_px;
  out.inliers = tv.inliers;
  out.parallax_deg = tv.median_parallax_deg;
  return out;
}

}  // namespace aploop::vo
