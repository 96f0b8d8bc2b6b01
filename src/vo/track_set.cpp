#include "track_set.hpp"

#include <algorithm>
#include <cmath>

namespace aploop::vo {

TrackSet::TrackSet(const camera::CameraModel& camera, const FeatureDetector& detector,
                   const FeatureTracker& tracker, const DepthFilter& depth_filter,
                   const FrameHistory& history)
    : camera_(&camera),
      detector_(&detector),
      tracker_(&tracker),
      depth_filter_(&depth_filter),
      history_(&history) {}

CloudPoint TrackSet::cloud_point(const Track& t) const {
  CloudPoint p;
  p.position = history_->T_world_cam[t.anchor] * (t.anchor_bearing / t.depth.rho);
  p.depth_sigma = static_cast<float>(std::sqrt(t.depth.variance) / (t.depth.rho * t.depth.rho));
  p.rgb = {t.grey, t.grey, t.grey};
  p.track_id = t.id;
  p.observations = static_cast<std::uint32_t>(t.seen);
  return p;
}

void TrackSet::retire(const Track& t) {
  if (depth_filter_->converged(t.depth)) retired_.push_back(cloud_point(t));
}

void TrackSet::clear() {
  for (const auto& t : tracks_) retire(t);
  tracks_.clear();
}

void TrackSet::track(const Pyramid& pyramid, const Eigen::Matrix3d& R_prev_cur, int frame,
                     bool prune, int oldest) {
  if (previous_.empty() || tracks_.empty()) {
    clear();
    return;
  }
  std::vector<cv::Point2f> from, to;
  std::vector<cv::Matx22f> warps;
  from.reserve(tracks_.size());
  to.reserve(tracks_.size());
  warps.reserve(tracks_.size());
  const Eigen::Matrix3d R_cur_prev = R_prev_cur.transpose();
  const bool warp = tracker_->options().rotation_warp;
  for (const auto& t : tracks_) {
    from.emplace_back(static_cast<float>(t.pixel.x()), static_cast<float>(t.pixel.y()));
    // The patch's local map under the predicted rotation: d(pixel') /
    // d(pixel) = J_project(R^T b) R^T J_unproject(pixel), both Jacobians
    // analytic in the camera model.
    camera::JacobianBearingPixel J_b;
    camera::JacobianPixelPoint J_p;
    const auto b = warp ? camera_->unproject(t.pixel, &J_b) : camera::Bearing{};
    const auto pr = camera_->project(R_cur_prev * t.bearing, warp && b.valid ? &J_p : nullptr);
    to.push_back(
        pr.valid ? cv::Point2f(static_cast<float>(pr.pixel.x()), static_cast<float>(pr.pixel.y()))
                 : from.back());
    cv::Matx22f A = cv::Matx22f::eye();
    if (warp && b.valid && pr.valid) {
      const Eigen::Matrix2d M = J_p * R_cur_prev * J_b;
      if (M.allFinite()) {
        A = cv::Matx22f(static_cast<float>(M(0, 0)), static_cast<float>(M(0, 1)),
                        static_cast<float>(M(1, 0)), static_cast<float>(M(1, 1)));
      }
    }
    warps.push_back(A);
  }
  const auto keep = tracker_->track(previous_, pyramid, from, to, warp ? &warps : nullptr);
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const Eigen::Vector2d px(to[i].x, to[i].y);
    const auto b = keep[i] ? camera_->unproject(px) : camera::Bearing{};
    if (!b.valid) {
      retire(t);
      continue;
    }
    t.pixel = px;
    t.bearing = b.bearing;
    t.obs.push_back({frame, px});
    ++t.seen;
    if (prune && !t.obs.empty() && t.obs.front().frame < oldest) {
      t.obs.erase(std::remove_if(t.obs.begin(), t.obs.end(),
                                 [&](const Observation& o) { return o.frame < oldest; }),
                  t.obs.end());
    }
    kept.push_back(std::move(t));
  }
  tracks_ = std::move(kept);
}

int TrackSet::add(const cv::Mat& grey, int frame, double rho_guess) {
  std::vector<cv::Point2f> existing;
  existing.reserve(tracks_.size());
  for (const auto& t : tracks_) {
    existing.emplace_back(static_cast<float>(t.pixel.x()), static_cast<float>(t.pixel.y()));
  }
  int added = 0;
  for (const auto& p : detector_->detect(grey, existing)) {
    const Eigen::Vector2d px(p.x, p.y);
    const auto b = camera_->unproject(px);
    if (!b.valid) continue;
    Track t;
    t.id = next_id_++;
    t.anchor = frame;
    t.anchor_bearing = b.bearing;
    t.grey = grey.at<std::uint8_t>(static_cast<int>(std::lround(p.y)),
                                   static_cast<int>(std::lround(p.x)));
    t.pixel = px;
    t.bearing = b.bearing;
    t.depth.rho = rho_guess;
    tracks_.push_back(std::move(t));
    ++added;
  }
  return added;
}

void TrackSet::remove(const std::vector<char>& drop) {
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (drop[i]) continue;
    kept.push_back(std::move(tracks_[i]));
  }
  tracks_ = std::move(kept);
}

PointCloud TrackSet::map_points() const {
  PointCloud cloud;
  cloud.colour = PointColour::grey;
  cloud.points = retired_;
  for (const auto& t : tracks_) {
    if (depth_filter_->converged(t.depth)) cloud.points.push_back(cloud_point(t));
  }
  return cloud;
}

}  // namespace aploop::vo
