#include "aploop/camera/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

bool Annulus::contains(const Eigen::Vector2d& pixel) const {
  const double r = (pixel - centre).norm();
  return r >= inner_radius && r <= outer_radius;
}

std::string Annulus::validate(std::string_view owner) const {
  Validator v(owner);
  v.finite("centre.x", centre.x()).finite("centre.y", centre.y());
  v.non_negative("inner_radius", inner_radius);
  v.check(outer_radius > inner_radius, "outer_radius", outer_radius,
          "> inner_radius (" + format_value(inner_radius) + ")");
  return v.message();
}

CameraModel::CameraModel(int width, int height) : width_(width), height_(height) {
  require(width > 0 && height > 0, "camera: image size must be positive, got " +
                                       std::to_string(width) + "x" + std::to_string(height));
}

void CameraModel::set_annulus(const std::optional<Annulus>& annulus) {
  if (annulus) {
    require_valid(annulus->validate());
  }
  annulus_ = annulus;
}

bool CameraModel::in_image(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() <= width_ - 0.5 &&
         pixel.y() <= height_ - 0.5;
}

Projection CameraModel::project(const Eigen::Vector3d& p_cam, JacobianPixelPoint* J) const {
  Projection out;
  if (!p_cam.allFinite() || p_cam.squaredNorm() == 0.0) {
    if (J) J->setZero();
    return out;
  }
  out.valid = project_impl(p_cam, out.pixel, J);
  if (!out.pixel.allFinite()) {
    out.pixel.setZero();
    out.valid = false;
  }
  out.valid = out.valid && in_image(out.pixel) && (!annulus_ || annulus_->contains(out.pixel));
  if (J && (!out.valid || !J->allFinite())) J->setZero();
  return out;
}

Bearing CameraModel::unproject(const Eigen::Vector2d& pixel, JacobianBearingPixel* J) const {
  Bearing out;
  if (!pixel.allFinite() || !in_image(pixel) || (annulus_ && !annulus_->contains(pixel))) {
    if (J) J->setZero();
    return out;
  }
  Eigen::Vector3d b;
  out.valid = unproject_impl(pixel, b);
  if (!b.allFinite() || b.squaredNorm() == 0.0) {
    out.valid = false;
  } else {
    out.bearing = b.normalized();
  }
  if (J) {
    J->setZero();
    if (out.valid) {
      // Implicit function theorem: pixel = project(b(pixel)), |b| = 1.
      JacobianPixelPoint Jp;
      Eigen::Vector2d reprojected;
      if (project_impl(out.bearing, reprojected, &Jp)) {
        Eigen::Matrix3d A;
        A.topRows<2>() = Jp;
        A.row(2) = out.bearing.transpose();
        // [J; b^T] X = [I; 0]: X is the first two columns of the inverse
        // (closed-form 3x3 inverse, non-singular since J b = 0 and rank J = 2).
        const double det = A.determinant();
        if (std::abs(det) > 1e-300) *J = A.inverse().leftCols<2>();
      }
    }
  }
  return out;
}

bool CameraModel::in_mask(const Eigen::Vector2d& pixel) const { return unproject(pixel).valid; }

cv::Mat CameraModel::mask() const {
  cv::Mat m(height_, width_, CV_8U);
  for (int v = 0; v < height_; ++v) {
    auto* row = m.ptr<std::uint8_t>(v);
    for (int u = 0; u < width_; ++u) row[u] = in_mask({u, v}) ? 255 : 0;
  }
  return m;
}

}  // namespace aploop::camera
