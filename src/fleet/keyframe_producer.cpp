#include "aploop/fleet/keyframe_producer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <opencv2/features2d.hpp>

#include "aploop/core/validate.hpp"

namespace aploop::fleet {

std::string KeyframeProducerOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("min_distance", min_distance)
      .positive("min_rotation_deg", min_rotation_deg)
      .positive("min_parallax_deg", min_parallax_deg)
      .at_least("min_features", min_features, 1)
      .positive("max_relative_depth_sigma", max_relative_depth_sigma)
      .at_least("orb_patch_size", orb_patch_size, 7);
  return v.message();
}

struct KeyframeProducer::Impl {
  std::string robot;
  std::uint64_t session;
  std::unique_ptr<camera::CameraModel> camera;
  Eigen::Isometry3d T_body_cam;
  KeyframeProducerOptions options;
  cv::Ptr<cv::ORB> orb;
  Eigen::Vector2d centre;
  bool have_pose = false;
  std::uint64_t next_id = 0;
  std::optional<Eigen::Isometry3d> last_kf_T_odom_body;
  std::map<std::int32_t, Eigen::Vector3d>
      last_kf_bearings;  ///< Track id -> bearing, odometry frame.

  // Median angle between each common track's bearing now and at the last
  // keyframe, both rotated into the odometry frame: the parallax.
  double median_parallax_deg(const std::vector<vo::TrackedFeature>& features,
                             const Eigen::Matrix3d& R_odom_cam) const {
    std::vector<double> angles;
    for (const auto& f : features) {
      const auto it = last_kf_bearings.find(f.track_id);
      if (it == last_kf_bearings.end()) continue;
      const double c = std::clamp(it->second.dot(R_odom_cam * f.bearing), -1.0, 1.0);
      angles.push_back(std::acos(c) * 180 / std::numbers::pi);
    }
    if (angles.empty()) return 180;  // nothing in common: a new place
    std::nth_element(angles.begin(), angles.begin() + static_cast<long>(angles.size() / 2),
                     angles.end());
    return angles[angles.size() / 2];
  }
};

KeyframeProducer::KeyframeProducer(std::string robot, std::uint64_t first_session,
                                   const camera::CameraModel& camera,
                                   const Eigen::Isometry3d& T_body_cam,
                                   const KeyframeProducerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  require_valid(options.validate());
  require(!robot.empty(), "keyframe producer: robot name is empty");
  impl_->robot = std::move(robot);
  impl_->session = first_session;
  impl_->camera = camera.clone();
  impl_->T_body_cam = T_body_cam;
  impl_->options = options;
  impl_->orb = cv::ORB::create(500, 1.2f, 1, options.orb_patch_size, 0, 2, cv::ORB::HARRIS_SCORE,
                               options.orb_patch_size);
  impl_->centre = camera.annulus() ? camera.annulus()->centre
                                   : Eigen::Vector2d(camera.width() / 2.0, camera.height() / 2.0);
}

KeyframeProducer::~KeyframeProducer() = default;

std::uint64_t KeyframeProducer::session() const { return impl_->session; }

std::optional<Keyframe> KeyframeProducer::add(double t, const cv::Mat& grey,
                                              const vo::FrameResult& result,
                                              const vo::Odometry& odometry) {
  return add(t, grey, result, odometry.tracked_features());
}

std::optional<Keyframe> KeyframeProducer::add(double t, const cv::Mat& grey,
                                              const vo::FrameResult& result,
                                              const std::vector<vo::TrackedFeature>& tracked) {
  Impl& m = *impl_;
  if (result.segment_start && m.have_pose) {
    // EVO restarted its frame: what follows is a new unknown for the merger.
    ++m.session;
    m.last_kf_T_odom_body.reset();
    m.last_kf_bearings.clear();
    m.have_pose = false;
  }
  if (!result.pose_valid || result.state != vo::TrackingState::tracking) return std::nullopt;
  m.have_pose = true;
  const Eigen::Isometry3d T_odom_body = result.pose;
  const Eigen::Isometry3d T_odom_cam = T_odom_body * m.T_body_cam;
  if (m.last_kf_T_odom_body) {
    const Eigen::Isometry3d d = m.last_kf_T_odom_body->inverse() * T_odom_body;
    const bool moved = d.translation().norm() >= m.options.min_distance;
    const bool turned = Eigen::AngleAxisd(d.linear()).angle() * 180 / std::numbers::pi >=
                        m.options.min_rotation_deg;
    if (!moved && !turned &&
        m.median_parallax_deg(tracked, T_odom_cam.linear()) < m.options.min_parallax_deg)
      return std::nullopt;
  }

  std::vector<cv::KeyPoint> keypoints;
  keypoints.reserve(tracked.size());
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const Eigen::Vector2d r = tracked[i].pixel - m.centre;
    const float angle = static_cast<float>(std::atan2(r.y(), r.x()) * 180 / std::numbers::pi);
    cv::KeyPoint kp(static_cast<float>(tracked[i].pixel.x()),
                    static_cast<float>(tracked[i].pixel.y()),
                    static_cast<float>(m.options.orb_patch_size), angle < 0 ? angle + 360 : angle);
    kp.class_id = static_cast<int>(i);  // survives ORB dropping border keypoints
    keypoints.push_back(kp);
  }
  cv::Mat descriptors;
  if (!keypoints.empty()) m.orb->compute(grey, keypoints, descriptors);
  if (static_cast<int>(keypoints.size()) < m.options.min_features) return std::nullopt;

  Keyframe kf;
  kf.robot = m.robot;
  kf.session = m.session;
  kf.id = m.next_id++;
  kf.stamp = t;
  kf.T_odom_body = T_odom_body;
  kf.T_body_cam = m.T_body_cam;
  const Eigen::Isometry3d T_cam_odom = T_odom_cam.inverse();
  m.last_kf_bearings.clear();
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    const vo::TrackedFeature& f = tracked[static_cast<std::size_t>(keypoints[k].class_id)];
    KeyframeFeature out;
    out.bearing = f.bearing.normalized();
    out.track_id = f.track_id;
    std::copy_n(descriptors.ptr<std::uint8_t>(static_cast<int>(k)), 32, out.descriptor.begin());
    if (f.has_depth) {
      const double range = (T_cam_odom * f.position).norm();
      if (range > 0 && f.depth_sigma / range < m.options.max_relative_depth_sigma) {
        out.rho = 1.0 / range;
        const double sigma_rho = f.depth_sigma * out.rho * out.rho;
        out.rho_variance = sigma_rho * sigma_rho;
      }
      if (f.converged) kf.map_points.push_back({f.track_id, f.position, f.depth_sigma});
    }
    m.last_kf_bearings[f.track_id] = T_odom_cam.linear() * out.bearing;
    kf.features.push_back(out);
  }
  m.last_kf_T_odom_body = T_odom_body;
  return kf;
}

}  // namespace aploop::fleet
