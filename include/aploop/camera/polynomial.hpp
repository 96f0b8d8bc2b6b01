#pragma once
// Polynomial omnidirectional model of Scaramuzza, Martinelli & Siegwart 2006
// (OCamCalib). A pixel relative to the centre, corrected by the affine matrix
// A = [c d; e 1], m' = A^-1 ((row, col) - (xc, yc)), maps to the ray
//   (m'_x, m'_y, a0 + a1 rho + ... + an rho^n),  rho = |m'|.
// Axes follow OCamCalib's cam2world: x along rows, y along columns, z the
// mirror axis (a0 < 0: the image centre sees -z).
//
// OCamCalib projects with a fitted inverse polynomial rho(theta), theta the
// elevation atan(z / |xy|), which is only good to its fitting tolerance. Here
// the inverse polynomial is kept (read, written, used as the first guess) and
// refined with safeguarded Newton steps on the forward polynomial, so
// project and unproject are exact inverses to round-off.

#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct PolynomialParams {
  std::vector<double> pol;           ///< a0..an of the forward (cam2world) polynomial.
  std::vector<double> invpol;        ///< rho(theta) coefficients (world2cam); fitted if empty.
  double xc = 239.5;                 ///< Centre row [px] (OCamCalib stores the row first).
  double yc = 319.5;                 ///< Centre column [px].
  double c = 1.0, d = 0.0, e = 0.0;  ///< Affine A = [c d; e 1].
  int width = 640, height = 480;
  [[nodiscard]] std::string validate(std::string_view owner = "polynomial") const;
};

/// Least-squares fit of OCamCalib's inverse polynomial rho(theta) over radii
/// [0, rho_max], raising the degree until the largest error is below
/// `tolerance_px` (as OCamCalib's findinvpoly); throws Error if degree 20 is
/// not enough.
std::vector<double> fit_inverse_polynomial(const std::vector<double>& pol, double rho_max,
                                           double tolerance_px = 0.01);

class PolynomialCamera final : public CameraModel {
 public:
  /// Fits params.invpol when empty (over the monotonic range).
  explicit PolynomialCamera(PolynomialParams params);
  [[nodiscard]] std::string type() const override { return "polynomial"; }
  [[nodiscard]] std::unique_ptr<CameraModel> clone() const override;
  [[nodiscard]] const PolynomialParams& params() const { return params_; }
  /// Largest rho (affine-corrected pixels) over which the elevation grows
  /// monotonically with rho: the model's domain.
  [[nodiscard]] double max_radius() const { return rho_max_; }
  /// Forward polynomial value f(rho) and its derivative.
  [[nodiscard]] double poly(double rho, double* derivative = nullptr) const;

 protected:
  bool project_impl(const Eigen::Vector3d& p, Eigen::Vector2d& pixel,
                    JacobianPixelPoint* J) const override;
  bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const override;

 private:
  [[nodiscard]] double elevation(double rho) const;
  PolynomialParams params_;
  double rho_max_;
  double theta_min_, theta_max_;
};

}  // namespace aploop::camera
