#include "aploop/camera/equirectangular.hpp"

#include <cmath>
#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

std::string EquirectangularParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("width", width).positive("height", height);
  return v.message();
}

namespace {
const EquirectangularParams& checked(const EquirectangularParams& p) {
  require_valid(p.validate());
  return p;
}
}  // namespace

EquirectangularCamera::EquirectangularCamera(const EquirectangularParams& params)
    : CameraModel(checked(params).width, params.height),
      params_(params),
      fx_(params.width / (2.0 * std::numbers::pi)),
      fy_(params.height / std::numbers::pi),
      cx_(params.width / 2.0 - 0.5),
      cy_(params.height / 2.0 - 0.5) {}

std::unique_ptr<CameraModel> EquirectangularCamera::clone() const {
  return std::make_unique<EquirectangularCamera>(*this);
}

bool EquirectangularCamera::project_impl(const Eigen::Vector3d& X, Eigen::Vector2d& pixel,
                                         JacobianPixelPoint* J) const {
  const double q2 = X.x() * X.x() + X.z() * X.z();
  const double q = std::sqrt(q2);
  const double n2 = X.squaredNorm();
  const bool valid = q > 1e-12 * std::sqrt(n2);  // the poles have no longitude
  const double lon = std::atan2(X.x(), X.z());
  const double lat = std::atan2(X.y(), q);
  pixel = {cx_ + fx_ * lon, cy_ + fy_ * lat};
  if (J) {
    if (!valid) {
      J->setZero();
    } else {
      // dlon = (z dx - x dz) / q^2; dlat = (q dy - y dq) / n^2, dq = (x dx + z dz) / q.
      J->row(0) << fx_ * X.z() / q2, 0.0, -fx_ * X.x() / q2;
      J->row(1) << -fy_ * X.y() * X.x() / (q * n2), fy_ * q / n2, -fy_ * X.y() * X.z() / (q * n2);
    }
  }
  return valid;
}

bool EquirectangularCamera::unproject_impl(const Eigen::Vector2d& pixel,
                                           Eigen::Vector3d& bearing) const {
  const double lon = (pixel.x() - cx_) / fx_;
  const double lat = (pixel.y() - cy_) / fy_;
  bearing = {std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon)};
  return std::abs(lat) < std::numbers::pi / 2;
}

}  // namespace aploop::camera
