#include "aploop/camera/equidistant.hpp"

#include <cmath>
#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

std::string EquidistantParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("fx", fx).positive("fy", fy).finite("cx", cx).finite("cy", cy);
  v.check(max_angle > 0.0 && max_angle < std::numbers::pi, "max_angle", max_angle, "in (0, pi)");
  v.positive("width", width).positive("height", height);
  return v.message();
}

namespace {
const EquidistantParams& checked(const EquidistantParams& p) {
  require_valid(p.validate());
  return p;
}
}  // namespace

EquidistantCamera::EquidistantCamera(const EquidistantParams& params)
    : CameraModel(checked(params).width, params.height), params_(params) {}

std::unique_ptr<CameraModel> EquidistantCamera::clone() const {
  return std::make_unique<EquidistantCamera>(*this);
}

bool EquidistantCamera::project_impl(const Eigen::Vector3d& X, Eigen::Vector2d& pixel,
                                     JacobianPixelPoint* J) const {
  const auto& p = params_;
  const double r = std::hypot(X.x(), X.y());
  const double n2 = X.squaredNorm();
  const double theta = std::atan2(r, X.z());
  const bool valid = theta <= p.max_angle;
  if (r <= 1e-9 * std::sqrt(n2)) {
    // On the axis: theta / r -> 1 / z (z > 0 here since max_angle < pi).
    const double z = X.z() > 0.0 ? X.z() : 1.0;
    pixel = {p.cx + p.fx * X.x() / z, p.cy + p.fy * X.y() / z};
    if (J) *J << p.fx / z, 0.0, 0.0, 0.0, p.fy / z, 0.0;
    return valid && X.z() > 0.0;
  }
  const double k = theta / r;
  pixel = {p.cx + p.fx * k * X.x(), p.cy + p.fy * k * X.y()};
  if (J) {
    // theta = atan2(r, z): dtheta = (z dr - r dz) / n^2, dr = (x dx + y dy) / r.
    const Eigen::RowVector3d dr(X.x() / r, X.y() / r, 0.0);
    Eigen::RowVector3d dtheta = X.z() / n2 * dr;
    dtheta.z() = -r / n2;
    const Eigen::RowVector3d dk = (dtheta * r - theta * dr) / (r * r);
    Eigen::RowVector3d du = X.x() * dk, dv = X.y() * dk;
    du.x() += k;
    dv.y() += k;
    J->row(0) = p.fx * du;
    J->row(1) = p.fy * dv;
  }
  return valid;
}

bool EquidistantCamera::unproject_impl(const Eigen::Vector2d& pixel,
                                       Eigen::Vector3d& bearing) const {
  const auto& p = params_;
  const Eigen::Vector2d m((pixel.x() - p.cx) / p.fx, (pixel.y() - p.cy) / p.fy);
  const double theta = m.norm();
  if (theta < 1e-12) {
    bearing = {m.x(), m.y(), 1.0};
  } else {
    const Eigen::Vector2d xy = std::sin(theta) / theta * m;
    bearing = {xy.x(), xy.y(), std::cos(theta)};
  }
  return theta <= p.max_angle;
}

}  // namespace aploop::camera
