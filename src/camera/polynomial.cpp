#include "aploop/camera/polynomial.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {

std::string PolynomialParams::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(pol.size() >= 2, "pol.size()", pol.size(), ">= 2 (a0 and a1)");
  for (std::size_t i = 0; i < pol.size() && v.ok(); ++i) {
    v.finite("pol[" + std::to_string(i) + "]", pol[i]);
  }
  if (v.ok()) v.check(pol[0] < 0.0, "pol[0]", pol[0], "< 0 (a0: the centre sees -z)");
  for (std::size_t i = 0; i < invpol.size() && v.ok(); ++i) {
    v.finite("invpol[" + std::to_string(i) + "]", invpol[i]);
  }
  v.finite("xc", xc).finite("yc", yc).finite("c", c).finite("d", d).finite("e", e);
  v.fail_if(
      v.ok() && std::abs(c - d * e) < 1e-9,
      "affine matrix [c d; e 1] must be invertible (c - d e = " + format_value(c - d * e) + ")");
  v.positive("width", width).positive("height", height);
  return v.message();
}

namespace {
double horner(const std::vector<double>& coeffs, double x, double* derivative) {
  double value = 0.0, slope = 0.0;
  for (auto it = coeffs.rbegin(); it != coeffs.rend(); ++it) {
    slope = slope * x + value;
    value = value * x + *it;
  }
  if (derivative) *derivative = slope;
  return value;
}

// Largest rho from 0 over which the elevation atan2(f(rho), rho) grows, i.e.
// rho f'(rho) - f(rho) > 0 (d/drho atan2(f, rho) = (rho f' - f) / (rho^2 + f^2)).
double monotone_limit(const std::vector<double>& pol, double search_limit) {
  const double step = 0.25;
  for (double rho = step; rho <= search_limit; rho += step) {
    double df = 0.0;
    const double f = horner(pol, rho, &df);
    if (rho * df - f <= 1e-9 * (std::abs(f) + rho)) return rho - step;
  }
  return search_limit;
}

const PolynomialParams& checked(const PolynomialParams& p) {
  require_valid(p.validate());
  return p;
}
}  // namespace

std::vector<double> fit_inverse_polynomial(const std::vector<double>& pol, double rho_max,
                                           double tolerance_px) {
  require(rho_max > 0.0, "fit_inverse_polynomial: rho_max must be > 0");
  const int samples = 400;
  std::vector<double> theta(samples), rho(samples);
  for (int i = 0; i < samples; ++i) {
    rho[i] = rho_max * i / (samples - 1);
    theta[i] = std::atan2(horner(pol, rho[i], nullptr), rho[i]);
  }
  for (int degree = 2; degree <= 20; ++degree) {
    Eigen::MatrixXd A(samples, degree + 1);
    Eigen::VectorXd y(samples);
    for (int i = 0; i < samples; ++i) {
      double t = 1.0;
      for (int k = 0; k <= degree; ++k, t *= theta[i]) A(i, k) = t;
      y(i) = rho[i];
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
    const double worst = (A * x - y).cwiseAbs().maxCoeff();
    if (worst <= tolerance_px) return {x.data(), x.data() + x.size()};
  }
  throw Error("fit_inverse_polynomial: no polynomial of degree <= 20 reaches " +
              std::to_string(tolerance_px) + " px");
}

PolynomialCamera::PolynomialCamera(PolynomialParams params)
    : CameraModel(checked(params).width, params.height), params_(std::move(params)) {
  const double diagonal = std::hypot(params_.width, params_.height);
  rho_max_ = monotone_limit(params_.pol, diagonal);
  require(rho_max_ > 1.0, "camera: polynomial elevation does not grow with the radius");
  theta_min_ = elevation(0.0);
  theta_max_ = elevation(rho_max_);
  if (params_.invpol.empty()) {
    // Fit over the image (not beyond the corner) and short of the monotone
    // limit, where rho(theta) becomes vertical. The result is only Newton's
    // first guess, so a looser fit is acceptable when 0.01 px is out of reach.
    const double corner =
        std::max(std::hypot(params_.xc, params_.yc),
                 std::hypot(params_.height - params_.xc, params_.width - params_.yc));
    const double range = std::min(0.95 * rho_max_, corner);
    for (double tolerance : {0.01, 0.1, 1.0, 10.0}) {
      try {
        params_.invpol = fit_inverse_polynomial(params_.pol, range, tolerance);
        break;
      } catch (const Error&) {
      }
    }
    require(!params_.invpol.empty(), "camera: cannot fit an inverse polynomial");
  }
}

std::unique_ptr<CameraModel> PolynomialCamera::clone() const {
  return std::make_unique<PolynomialCamera>(*this);
}

double PolynomialCamera::poly(double rho, double* derivative) const {
  return horner(params_.pol, rho, derivative);
}

double PolynomialCamera::elevation(double rho) const { return std::atan2(poly(rho), rho); }

bool PolynomialCamera::unproject_impl(const Eigen::Vector2d& pixel,
                                      Eigen::Vector3d& bearing) const {
  const auto& p = params_;
  // OCamCalib cam2world: m' = A^-1 ((row, col) - (xc, yc)), A = [c d; e 1].
  const double dr = pixel.y() - p.xc, dc = pixel.x() - p.yc;
  const double inv_det = 1.0 / (p.c - p.d * p.e);
  const double mx = inv_det * (dr - p.d * dc);
  const double my = inv_det * (-p.e * dr + p.c * dc);
  const double rho = std::hypot(mx, my);
  bearing = {mx, my, poly(rho)};
  return rho <= rho_max_;
}

bool PolynomialCamera::project_impl(const Eigen::Vector3d& X, Eigen::Vector2d& pixel,
                                    JacobianPixelPoint* J) const {
  const auto& p = params_;
  const double r = std::hypot(X.x(), X.y());
  const double n = X.norm();
  pixel = {p.yc, p.xc};
  if (J) J->setZero();
  if (r <= 1e-12 * n) return false;  // on the axis: the camera itself
  const double theta = std::atan2(X.z(), r);
  if (theta < theta_min_ || theta > theta_max_) return false;
  // Solve elevation(rho) = theta: start from OCamCalib's inverse polynomial,
  // then Newton on F(rho) = z rho - r f(rho) = 0 (unit-free after dividing
  // by n), kept inside a shrinking bracket [lo, hi] (monotone elevation).
  double lo = 0.0, hi = rho_max_;
  double rho = std::clamp(horner(p.invpol, theta, nullptr), lo, hi);
  const double zs = X.z() / n, rs = r / n;
  for (int it = 0; it < 100; ++it) {
    double df = 0.0;
    const double f = poly(rho, &df);
    const double F = zs * rho - rs * f;  // decreasing in rho, < 0 when rho is too large
    if (F < 0.0) {
      hi = rho;
    } else {
      lo = rho;
    }
    const double dF = zs - rs * df;  // < 0 inside the domain
    double next = dF < 0.0 ? rho - F / dF : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - rho);
    rho = next;
    if (step <= 1e-13 * (1.0 + rho) || hi - lo <= 1e-13 * (1.0 + rho)) break;
  }
  const double mx = rho * X.x() / r, my = rho * X.y() / r;
  // world2cam: (row, col) = A m' + (xc, yc).
  pixel = {p.e * mx + my + p.yc, p.c * mx + p.d * my + p.xc};
  if (J) {
    // Implicit derivative of rho(X) from F(rho, X) = z rho - r f(rho) = 0.
    double df = 0.0;
    const double f = poly(rho, &df);
    const double dF_drho = X.z() - r * df;
    if (dF_drho == 0.0) return false;
    const Eigen::RowVector3d dF_dX(-f * X.x() / r, -f * X.y() / r, rho);
    const Eigen::RowVector3d drho = -dF_dX / dF_drho;
    const double r3 = r * r * r;
    Eigen::Matrix<double, 2, 3> dm;
    dm.row(0) = X.x() / r * drho;
    dm.row(1) = X.y() / r * drho;
    dm(0, 0) += rho * X.y() * X.y() / r3;
    dm(0, 1) -= rho * X.x() * X.y() / r3;
    dm(1, 0) -= rho * X.x() * X.y() / r3;
    dm(1, 1) += rho * X.x() * X.x() / r3;
    Eigen::Matrix2d A;  // rows: u (col), v (row)
    A << p.e, 1.0, p.c, p.d;
    *J = A * dm;
  }
  return true;
}

}  // namespace aploop::camera
