#include "aploop/camera/unified.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

std::string UnifiedParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("xi", xi).positive("fx", fx).positive("fy", fy).finite("skew", skew);
  v.finite("cx", cx).finite("cy", cy);
  v.finite("k1", k1).finite("k2", k2).finite("p1", p1).finite("p2", p2);
  v.positive("width", width).positive("height", height);
  return v.message();
}

namespace {
const UnifiedParams& checked(const UnifiedParams& p) {
  require_valid(p.validate());
  return p;
}

// First radius where the radial distortion r (1 + k1 r^2 + k2 r^4) stops
// growing (its derivative 1 + 3 k1 r^2 + 5 k2 r^4 reaches zero), with a
// margin; beyond it the distortion is not invertible.
double monotone_radius(double k1, double k2) {
  const double limit = 1e3;
  double r = 0.0;
  const double step = 1e-3;
  while (r < limit) {
    const double r2 = (r + step) * (r + step);
    if (1.0 + 3.0 * k1 * r2 + 5.0 * k2 * r2 * r2 <= 0.05) return r;
    r += r < 10.0 ? step : 0.1;
  }
  return limit;
}
}  // namespace

UnifiedCamera::UnifiedCamera(const UnifiedParams& params)
    : CameraModel(checked(params).width, params.height),
      params_(params),
      r_max_(monotone_radius(params.k1, params.k2)) {
  // Lifting needs 1 + (1 - xi^2) r^2 > 0 (Mei 2007): for xi > 1 the plane
  // radius is bounded by 1 / sqrt(xi^2 - 1).
  if (params.xi > 1.0)
    r_max_ = std::min(r_max_, (1.0 - 1e-9) / std::sqrt(params.xi * params.xi - 1.0));
}

std::unique_ptr<CameraModel> UnifiedCamera::clone() const {
  return std::make_unique<UnifiedCamera>(*this);
}

void UnifiedCamera::distort(const Eigen::Vector2d& m, Eigen::Vector2d& md,
                            Eigen::Matrix2d* J) const {
  const auto& p = params_;
  const double x = m.x(), y = m.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + p.k1 * r2 + p.k2 * r2 * r2;
  md.x() = x * radial + 2.0 * p.p1 * x * y + p.p2 * (r2 + 2.0 * x * x);
  md.y() = y * radial + p.p1 * (r2 + 2.0 * y * y) + 2.0 * p.p2 * x * y;
  if (J) {
    const double dr = 2.0 * p.k1 + 4.0 * p.k2 * r2;  // d radial / d(x or y) = dr * x
    (*J)(0, 0) = radial + x * dr * x + 2.0 * p.p1 * y + 6.0 * p.p2 * x;
    (*J)(0, 1) = x * dr * y + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
    (*J)(1, 0) = y * dr * x + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
    (*J)(1, 1) = radial + y * dr * y + 6.0 * p.p1 * y + 2.0 * p.p2 * x;
  }
}

bool UnifiedCamera::project_impl(const Eigen::Vector3d& X, Eigen::Vector2d& pixel,
                                 JacobianPixelPoint* J) const {
  const auto& p = params_;
  const double n = X.norm();
  const double D = X.z() + p.xi * n;
  // Domain (Mei 2007): z_s > -min(xi, 1/xi); for xi = 0 this is z > 0.
  const double zmin = p.xi <= 1.0 ? -p.xi : -1.0 / p.xi;
  bool valid = X.z() > (zmin + 1e-12) * n && D > 1e-12 * n;
  const double Dsafe = valid ? D : n;
  const Eigen::Vector2d m(X.x() / Dsafe, X.y() / Dsafe);
  valid = valid && m.norm() <= r_max_;
  Eigen::Vector2d md;
  Eigen::Matrix2d Jd;
  distort(m, md, J ? &Jd : nullptr);
  pixel = {p.fx * md.x() + p.skew * md.y() + p.cx, p.fy * md.y() + p.cy};
  if (J) {
    if (!valid) {
      J->setZero();
      return false;
    }
    // dm/dX = (E D - X_xy dD/dX) / D^2, dD/dX = xi X / n + e_z.
    Eigen::RowVector3d dD = p.xi * X.transpose() / n;
    dD.z() += 1.0;
    Eigen::Matrix<double, 2, 3> dm;
    dm.row(0) = -m.x() / D * dD;
    dm.row(1) = -m.y() / D * dD;
    dm(0, 0) += 1.0 / D;
    dm(1, 1) += 1.0 / D;
    Eigen::Matrix2d K;
    K << p.fx, p.skew, 0.0, p.fy;
    *J = K * Jd * dm;
  }
  return valid;
}

bool UnifiedCamera::unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const {
  const auto& p = params_;
  const double yd = (pixel.y() - p.cy) / p.fy;
  const double xd = (pixel.x() - p.cx - p.skew * yd) / p.fx;
  const Eigen::Vector2d target(xd, yd);
  // Newton on distort(m) = target, starting from the distorted point.
  Eigen::Vector2d m = target;
  bool converged = false;
  for (int it = 0; it < 30; ++it) {
    Eigen::Vector2d md;
    Eigen::Matrix2d Jd;
    distort(m, md, &Jd);
    const Eigen::Vector2d r = md - target;
    if (r.norm() <= 1e-15 * (1.0 + target.norm())) {
      converged = true;
      break;
    }
    if (std::abs(Jd.determinant()) < 1e-12) break;
    m -= Jd.inverse() * r;
    if (!m.allFinite() || m.norm() > 10.0 * (r_max_ + 1.0)) break;
  }
  if (!converged) {
    Eigen::Vector2d md;
    distort(m, md, nullptr);
    converged = m.allFinite() && (md - target).norm() <= 1e-11 * (1.0 + target.norm());
  }
  const double r2 = m.squaredNorm();
  const double disc = 1.0 + (1.0 - p.xi * p.xi) * r2;
  if (!converged || !(m.norm() <= r_max_) || disc < 0.0) {
    bearing = Eigen::Vector3d::UnitZ();
    return false;
  }
  // Lift to the sphere (Mei 2007, eq. 4).
  const double factor = (p.xi + std::sqrt(disc)) / (1.0 + r2);
  bearing = {factor * m.x(), factor * m.y(), factor - p.xi};
  return true;
}

}  // namespace aploop::camera
