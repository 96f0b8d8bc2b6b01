#include "aploop/camera/hyperbolic.hpp"

#include <cmath>

#include "aploop/camera/unified.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

std::string HyperbolicParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("a", a).positive("b", b).positive("scale", scale).finite("cx", cx).finite("cy", cy);
  v.positive("width", width).positive("height", height);
  v.non_negative("inner_radius", inner_radius);
  v.check(outer_radius > inner_radius, "outer_radius", outer_radius,
          "> inner_radius (" + format_value(inner_radius) + ")");
  return v.message();
}

namespace {
const HyperbolicParams& checked(const HyperbolicParams& p) {
  require_valid(p.validate());
  return p;
}
}  // namespace

HyperbolicCamera::HyperbolicCamera(const HyperbolicParams& params)
    : CameraModel(checked(params).width, params.height),
      params_(params),
      eps_(std::sqrt(params.a * params.a + params.b * params.b)) {
  set_annulus(Annulus{{params.cx, params.cy}, params.inner_radius, params.outer_radius});
}

std::unique_ptr<CameraModel> HyperbolicCamera::clone() const {
  return std::make_unique<HyperbolicCamera>(*this);
}

Eigen::Vector3d HyperbolicCamera::mirror_point(const Eigen::Vector2d& pixel) const {
  const auto& p = params_;
  // o'_x along rows, o'_y along columns (OCamCalib axes, see header).
  const double mx = p.scale * (pixel.y() - p.cy);
  const double my = p.scale * (pixel.x() - p.cx);
  const double mz = p.a / p.b * std::sqrt(mx * mx + my * my + p.b * p.b);
  return {mx, my, mz};
}

bool HyperbolicCamera::unproject_impl(const Eigen::Vector2d& pixel,
                                      Eigen::Vector3d& bearing) const {
  // e_H = normalise(m - F1) (spec vo.md); defined over the whole image plane.
  bearing = mirror_point(pixel) - viewpoint_in_robot();
  return true;
}

bool HyperbolicCamera::project_impl(const Eigen::Vector3d& w, Eigen::Vector2d& pixel,
                                    JacobianPixelPoint* J) const {
  const auto& p = params_;
  const double n = w.norm();
  // Line F1 + t w meets the upper sheet at t = b^2 / (a |w| - eps w_z): the
  // positive root of t^2 (b^2 w_z^2 - a^2 w_r^2) + 2 eps b^2 w_z t + b^4 = 0,
  // written as 2C / (-B + sqrt(disc)) to avoid cancellation (eps^2 - b^2 = a^2).
  const double g = p.a * n - eps_ * w.z();
  const bool valid = g > 1e-12 * n * p.a;
  const double k = valid ? p.b * p.b / (p.scale * g) : 0.0;
  const double ox = k * w.x();  // along rows
  const double oy = k * w.y();  // along columns
  pixel = {p.cx + oy, p.cy + ox};
  if (J) {
    if (!valid) {
      J->setZero();
    } else {
      // d o' / dw = (b^2 / s) [ E / g - w_xy (dg/dw)^T / g^2 ],  dg/dw = a w / n - eps e_z.
      Eigen::RowVector3d dg = p.a * w.transpose() / n;
      dg.z() -= eps_;
      Eigen::RowVector3d dox = -ox / g * dg;
      Eigen::RowVector3d doy = -oy / g * dg;
      dox.x() += k;
      doy.y() += k;
      J->row(0) = doy;
      J->row(1) = dox;
    }
  }
  return valid;
}

Eigen::Vector3d HyperbolicCamera::image_to_robot(const Eigen::Vector2d& pixel, double d) const {
  const Eigen::Vector3d m = mirror_point(pixel);
  return m + d * (m - viewpoint_in_robot()).normalized();
}

Projection HyperbolicCamera::robot_to_image(const Eigen::Vector3d& o_robot) const {
  return project(o_robot - viewpoint_in_robot());
}

double HyperbolicCamera::printed_inverse_radius(const HyperbolicParams& p,
                                                const Eigen::Vector3d& o) {
  const double eps2 = p.a * p.a + p.b * p.b;
  const double rho = o.head<2>().norm();
  return rho / (rho * rho * eps2 / (p.b * p.b) - 1.0) * (o.z() * std::sqrt(eps2) + p.a);
}

UnifiedParams HyperbolicCamera::to_unified() const {
  // With w unit: o' = (b^2 / (s eps)) w_xy / (a/eps - w_z). Flipping z
  // (z_u = -w_z) gives Mei's m = w_xy / (z_u + xi) with xi = a / eps.
  // Swapping x and y maps OCamCalib axes (x along rows) to OpenCV's.
  UnifiedParams u;
  u.xi = params_.a / eps_;
  u.fx = u.fy = params_.b * params_.b / (params_.scale * eps_);
  u.cx = params_.cx;
  u.cy = params_.cy;
  u.width = params_.width;
  u.height = params_.height;
  return u;
}

}  // namespace aploop::camera
