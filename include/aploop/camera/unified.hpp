#pragma once
// Unified projection model (Geyer-Daniilidis 2000; Mei & Rives 2007, as in
// OpenCV's omnidir module): the point is projected onto the unit sphere,
// then perspectively from (0, 0, -xi) onto the normalised plane, distorted
// with radial-tangential k1 k2 p1 p2 and mapped with K = [fx s cx; 0 fy cy].
//
// Unlike cv::omnidir::undistortPoints, unproject lifts back onto the full
// sphere: for xi > 1 rays up to z/|p| > -1/xi (more than 90 degrees from the
// axis) round-trip. Distortion is inverted with Newton iterations, valid up
// to the normalised radius where the radial distortion stops being monotonic.
// Axes as OpenCV: x along u, y along v, z the optical axis.

#include <string>
#include <string_view>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct UnifiedParams {
  double xi = 1.0;  ///< Mirror parameter (0 = pinhole, 1 = parabolic).
  double fx = 300.0, fy = 300.0;
  double skew = 0.0;  ///< K(0,1), OpenCV omnidir's "s".
  double cx = 239.5, cy = 239.5;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
  int width = 480, height = 480;
  [[nodiscard]] std::string validate(std::string_view owner = "unified") const;
};

class UnifiedCamera final : public CameraModel {
 public:
  explicit UnifiedCamera(const UnifiedParams& params);
  [[nodiscard]] std::string type() const override { return "unified"; }
  [[nodiscard]] std::unique_ptr<CameraModel> clone() const override;
  [[nodiscard]] const UnifiedParams& params() const { return params_; }
  /// Largest undistorted normalised radius the model accepts.
  [[nodiscard]] double max_normalised_radius() const { return r_max_; }

 protected:
  bool project_impl(const Eigen::Vector3d& p, Eigen::Vector2d& pixel,
                    JacobianPixelPoint* J) const override;
  bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const override;

 private:
  void distort(const Eigen::Vector2d& m, Eigen::Vector2d& md, Eigen::Matrix2d* J) const;
  UnifiedParams params_;
  double r_max_;
};

}  // namespace aploop::camera
