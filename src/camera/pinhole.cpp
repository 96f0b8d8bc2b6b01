#include "aploop/camera/pinhole.hpp"

#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

std::string PinholeParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("fx", fx).positive("fy", fy).finite("cx", cx).finite("cy", cy);
  v.positive("width", width).positive("height", height);
  return v.message();
}

namespace {
const PinholeParams& checked(const PinholeParams& p) {
  require_valid(p.validate());
  return p;
}
}  // namespace

PinholeCamera::PinholeCamera(const PinholeParams& params)
    : CameraModel(checked(params).width, params.height), params_(params) {}

std::unique_ptr<CameraModel> PinholeCamera::clone() const {
  return std::make_unique<PinholeCamera>(*this);
}

bool PinholeCamera::project_impl(const Eigen::Vector3d& X, Eigen::Vector2d& pixel,
                                 JacobianPixelPoint* J) const {
  const auto& p = params_;
  const bool valid = X.z() > 1e-12 * X.norm();
  const double z = valid ? X.z() : 1.0;
  pixel = {p.fx * X.x() / z + p.cx, p.fy * X.y() / z + p.cy};
  if (J) {
    *J << p.fx / z, 0.0, -p.fx * X.x() / (z * z), 0.0, p.fy / z, -p.fy * X.y() / (z * z);
  }
  return valid;
}

bool PinholeCamera::unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const {
  const auto& p = params_;
  bearing = {(pixel.x() - p.cx) / p.fx, (pixel.y() - p.cy) / p.fy, 1.0};
  return true;
}

}  // namespace aploop::camera
