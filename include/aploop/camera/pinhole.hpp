#pragma once
// Ideal pinhole camera (no distortion), for peers that need perspective
// views: pixel = (fx x/z + cx, fy y/z + cy), valid for z > 0. OpenCV axes.

#include <string>
#include <string_view>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct PinholeParams {
  double fx = 320.0, fy = 320.0, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;
  [[nodiscard]] std::string validate(std::string_view owner = "pinhole") const;
};

class PinholeCamera final : public CameraModel {
 public:
  explicit PinholeCamera(const PinholeParams& params);
  [[nodiscard]] std::string type() const override { return "pinhole"; }
  [[nodiscard]] std::unique_ptr<CameraModel> clone() const override;
  [[nodiscard]] const PinholeParams& params() const { return params_; }

 protected:
  bool project_impl(const Eigen::Vector3d& p, Eigen::Vector2d& pixel,
                    JacobianPixelPoint* J) const override;
  bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const override;

 private:
  PinholeParams params_;
};

}  // namespace aploop::camera
