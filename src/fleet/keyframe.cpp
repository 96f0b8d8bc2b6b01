#include "aploop/fleet/keyframe.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace aploop::fleet {

int hamming(const Descriptor& a, const Descriptor& b) {
  int d = 0;
  for (std::size_t i = 0; i < a.size(); i += 8) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, a.data() + i, 8);
    std::memcpy(&y, b.data() + i, 8);
    d += std::popcount(x ^ y);
  }
  return d;
}

double KeyframeFeature::depth_sigma() const { return std::sqrt(rho_variance) / (rho * rho); }

namespace {
bool finite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }
bool rotation_ok(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0;
}
}  // namespace

std::string Keyframe::validate() const {
  const std::string where =
      "keyframe " + robot + "#" + std::to_string(session) + "/" + std::to_string(id) + ": ";
  if (robot.empty()) return where + "robot name is empty";
  if (!std::isfinite(stamp)) return where + "stamp is not finite";
  if (!finite(T_odom_body) || !rotation_ok(T_odom_body))
    return where + "T_odom_body is not a finite rigid pose";
  if (!finite(T_body_cam) || !rotation_ok(T_body_cam))
    return where + "T_body_cam is not a finite rigid pose";
  for (std::size_t i = 0; i < features.size(); ++i) {
    const KeyframeFeature& f = features[i];
    const std::string at = where + "feature " + std::to_string(i) + ": ";
    if (!f.bearing.allFinite() || std::abs(f.bearing.norm() - 1.0) > 1e-6)
      return at + "bearing is not a unit vector";
    if (!std::isfinite(f.rho) || !std::isfinite(f.rho_variance) || f.rho_variance < 0)
      return at + "inverse depth or its variance is not finite and >= 0";
  }
  for (std::size_t i = 0; i < map_points.size(); ++i) {
    const MapPoint& p = map_points[i];
    if (!p.position.allFinite() || !std::isfinite(p.sigma) || p.sigma < 0)
      return where + "map point " + std::to_string(i) + ": position or sigma not finite";
  }
  return "";
}

std::string SessionKey::str() const { return robot + "#" + std::to_string(session); }

}  // namespace aploop::fleet
