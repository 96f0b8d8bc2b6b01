#pragma once
// One interface for every camera model of aploop (design.md, issue 3):
// project a 3-D point given in the camera frame to a pixel, unproject a pixel
// to a unit bearing vector, both with a validity flag and analytic Jacobians,
// plus the image mask of the valid region.
//
// Conventions used by every model:
// - Pixels follow OpenCV: (u, v) = (column, row), the centre of the top-left
//   pixel is (0, 0), so the image covers [-0.5, w - 0.5] x [-0.5, h - 0.5].
// - Every model is central: bearings start at the camera frame's origin (the
//   single effective viewpoint). Bearings may point anywhere on the sphere,
//   including more than 90 degrees away from the model's axis.
// - When `valid` is false the returned numbers are finite but meaningless;
//   callers must check the flag (never NaN, so a forgotten check cannot
//   poison a least-squares problem silently).

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace aploop::camera {

/// Result of CameraModel::project.
struct Projection {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  bool valid = false;
};

/// Result of CameraModel::unproject: a unit bearing in the camera frame.
struct Bearing {
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();
  bool valid = false;
};

/// Annulus of valid pixels around `centre`: inner_radius <= |p - centre| <=
/// outer_radius. For catadioptric cameras the outer circle is the mirror rim
/// and the inner one hides the camera's own reflection.
struct Annulus {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double inner_radius = 0.0;
  double outer_radius = 1e300;
  [[nodiscard]] bool contains(const Eigen::Vector2d& pixel) const;
  /// Empty when valid, else names the broken constraint.
  [[nodiscard]] std::string validate(std::string_view owner = "annulus") const;
};

using JacobianPixelPoint = Eigen::Matrix<double, 2, 3>;    ///< d pixel / d p_cam
using JacobianBearingPixel = Eigen::Matrix<double, 3, 2>;  ///< d bearing / d pixel

class CameraModel {
 public:
  virtual ~CameraModel() = default;

  /// Model name as used in calibration files: "hyperbolic", "polynomial",
  /// "unified", "pinhole", "equidistant", "equirectangular".
  [[nodiscard]] virtual std::string type() const = 0;
  [[nodiscard]] virtual std::unique_ptr<CameraModel> clone() const = 0;

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

  /// Projects `p_cam` (any non-zero scale: only the direction matters). Valid
  /// when the model's domain contains the ray and the pixel lies inside the
  /// image and the mask annulus. With `J_pixel_point`, fills the analytic
  /// Jacobian of the pixel with respect to `p_cam` (zero when invalid).
  Projection project(const Eigen::Vector3d& p_cam,
                     JacobianPixelPoint* J_pixel_point = nullptr) const;

  /// Unprojects `pixel` to a unit bearing. Valid inside the mask. With
  /// `J_bearing_pixel`, fills the analytic Jacobian of the unit bearing with
  /// respect to the pixel. It is obtained from the projection Jacobian by the
  /// implicit function theorem (project(unproject(x)) = x and |b| = 1 give
  /// [J_pixel_point; b^T] * J_bearing_pixel = [I; 0]), so it is exact for
  /// every model without a second hand-written derivative.
  Bearing unproject(const Eigen::Vector2d& pixel,
                    JacobianBearingPixel* J_bearing_pixel = nullptr) const;

  /// True when `pixel` is inside the image, the annulus and the model's domain.
  [[nodiscard]] bool in_mask(const Eigen::Vector2d& pixel) const;

  /// 8-bit mask (255 = valid) evaluated at the pixel centres.
  [[nodiscard]] cv::Mat mask() const;

  [[nodiscard]] const std::optional<Annulus>& annulus() const { return annulus_; }
  /// Restricts the valid region to an annulus; throws Error if it is invalid.
  void set_annulus(const std::optional<Annulus>& annulus);

 protected:
  CameraModel(int width, int height);
  CameraModel(const CameraModel&) = default;
  CameraModel& operator=(const CameraModel&) = default;

  /// Model-specific projection without image-bounds and mask checks. Returns
  /// false outside the model's own domain (pixel still finite).
  virtual bool project_impl(const Eigen::Vector3d& p_cam, Eigen::Vector2d& pixel,
                            JacobianPixelPoint* J) const = 0;
  /// Model-specific unprojection to a unit bearing without bounds and mask
  /// checks. Returns false outside the model's own domain.
  virtual bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const = 0;

 private:
  [[nodiscard]] bool in_image(const Eigen::Vector2d& pixel) const;
  int width_;
  int height_;
  std::optional<Annulus> annulus_;
};

}  // namespace aploop::camera
