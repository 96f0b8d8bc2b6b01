#pragma once
// Equidistant fisheye (Kannala & Brandt 2006 with k1..k4 = 0): the image
// radius is proportional to the angle from the optical axis,
// pixel = c + f theta (x, y) / |(x, y)|, theta = atan2(|(x, y)|, z). Valid up
// to max_angle (may exceed 90 degrees). OpenCV axes.

#include <string>
#include <string_view>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct EquidistantParams {
  double fx = 150.0, fy = 150.0, cx = 239.5, cy = 239.5;
  double max_angle = 1.6580627893946132;  ///< 95 degrees: a 190-degree lens [rad], < pi.
  int width = 480, height = 480;
  [[nodiscard]] std::string validate(std::string_view owner = "equidistant") const;
};

class EquidistantCamera final : public CameraModel {
 public:
  explicit EquidistantCamera(const EquidistantParams& params);
  [[nodiscard]] std::string type() const override { return "equidistant"; }
  [[nodiscard]] std::unique_ptr<CameraModel> clone() const override;
  [[nodiscard]] const EquidistantParams& params() const { return params_; }

 protected:
  bool project_impl(const Eigen::Vector3d& p, Eigen::Vector2d& pixel,
                    JacobianPixelPoint* J) const override;
  bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const override;

 private:
  EquidistantParams params_;
};

}  // namespace aploop::camera
