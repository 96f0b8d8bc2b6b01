#pragma once
// Equirectangular (longitude-latitude) panorama covering the whole sphere:
// u = cx + lon W / (2 pi), v = cy + lat H / pi with lon = atan2(x, z) in
// (-pi, pi] and lat = atan2(y, |(x, z)|); z forward, x right, y down (OpenCV
// axes). The seam lon = +-pi is the image's left/right edge; the poles (the
// top and bottom edges) are the only invalid directions.

#include <string>
#include <string_view>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct EquirectangularParams {
  int width = 960, height = 480;
  [[nodiscard]] std::string validate(std::string_view owner = "equirectangular") const;
};

class EquirectangularCamera final : public CameraModel {
 public:
  explicit EquirectangularCamera(const EquirectangularParams& params);
  [[nodiscard]] std::string type() const override { return "equirectangular"; }
  [[nodiscard]] std::unique_ptr<CameraModel> clone() const override;
  [[nodiscard]] const EquirectangularParams& params() const { return params_; }

 protected:
  bool project_impl(const Eigen::Vector3d& p, Eigen::Vector2d& pixel,
                    JacobianPixelPoint* J) const override;
  bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const override;

 private:
  EquirectangularParams params_;
  double fx_, fy_, cx_, cy_;
};

}  // namespace aploop::camera
