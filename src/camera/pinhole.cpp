#include "aploop/camera/pinhole.hpp"

#include <cmath>

#include "aploop/core/error.hpp"

namespace aploop::camera {

std::string PinholeParams::validate() const {
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    return "pinhole.fx/fy must be > 0";
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) return "pinhole.cx/cy must be finite";
  if (width <= 0 || height <= 0) return "pinhole.width/height must be > 0";
  return {};
}

namespace {
const PinholeParams& checked(const PinholeParams& p) {
  const std::string problem = p.validate();
  require(problem.empty(), "camera: " + problem);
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
