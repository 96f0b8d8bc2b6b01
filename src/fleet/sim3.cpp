#include "aploop/fleet/sim3.hpp"

#include <algorithm>
#include <cmath>

namespace aploop::fleet {

Sim3 Sim3::from_matrix(const Eigen::Matrix4d& M) {
  Sim3 out;
  const Eigen::Matrix3d sR = M.topLeftCorner<3, 3>();
  // Umeyama's sR has the scale as the cube root of its determinant.
  out.scale = std::cbrt(sR.determinant());
  out.R = sR / out.scale;
  out.t = M.topRightCorner<3, 1>();
  return out;
}

bool Sim3::finite() const {
  return std::isfinite(scale) && scale > 0 && R.allFinite() && t.allFinite();
}

Sim3Difference difference(const Sim3& a, const Sim3& b) {
  Sim3Difference d;
  const Eigen::Matrix3d dR = a.R.transpose() * b.R;
  d.rotation_rad = std::acos(std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0));
  d.log_scale = std::abs(std::log(b.scale / a.scale));
  d.translation = (a.t - b.t).norm();
  return d;
}

}  // namespace aploop::fleet
