#pragma once
// Hyperbolic-mirror catadioptric camera of the thesis (spec vo.md).
//
// Mirror z^2/a^2 - r^2/b^2 = 1 (upper sheet, rotationally symmetric about z),
// foci F1 = (0, 0, +eps) and F2 = (0, 0, -eps), eps = sqrt(a^2 + b^2), in the
// robot frame whose origin is the midpoint of the foci. An image point o'
// (pixels relative to the image centre) is scaled to the mirror with
// s = r / r' (mirror radius over its radius in the image): the mirror point is
//   m(o') = (s o'_x, s o'_y, (a/b) sqrt(s^2 |o'|^2 + b^2)),
// and the world ray leaves m along e_H = normalise(m - F1), so every ray
// passes through F1: the single effective viewpoint. The camera frame of
// this model therefore has its origin at F1 (translation (0, 0, eps) from the
// robot origin) and the robot-frame axes.
//
// Axes: z is the mirror axis pointing from the camera toward the mirror (the
// image centre sees -z, i.e. the camera itself). As in OCamCalib, o'_x runs
// along image rows (v) and o'_y along columns (u), so this model and the
// polynomial model share one camera frame.
//
// Exact inverse (derived here, the printed one is wrong, see
// printed_inverse_radius): a point p (camera frame, w = p) lies on the ray
// through the mirror point F1 + t w with t = b^2 / (a |w| - eps w_z), the
// positive root of the line-hyperboloid intersection, hence
//   o' = b^2 w_xy / (s (a |w| - eps w_z)),   valid iff a |w| > eps w_z.
// This is exactly the unified (Geyer-Daniilidis / Mei 2007) model with
// xi = a / eps, focal length b^2 / (s eps) and the z axis flipped
// (to_unified()).

#include <string>
#include <string_view>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct UnifiedParams;

struct HyperbolicParams {
  double a = 0.021;             ///< Mirror semi-axis along z [m].
  double b = 0.018;             ///< Mirror semi-axis across [m].
  double scale = 0.035 / 235;   ///< s: mirror metres per image pixel (s = r / r').
  double cx = 239.5;            ///< Image centre, column [px].
  double cy = 239.5;            ///< Image centre, row [px].
  int width = 480;              ///< Image width [px].
  int height = 480;             ///< Image height [px].
  double inner_radius = 40.0;   ///< Mask: the camera's own reflection [px].
  double outer_radius = 235.0;  ///< Mask: the mirror rim [px].
  /// Empty when valid, else names the field and the broken constraint.
  [[nodiscard]] std::string validate(std::string_view owner = "hyperbolic") const;
};

class HyperbolicCamera final : public CameraModel {
 public:
  explicit HyperbolicCamera(const HyperbolicParams& params);
  [[nodiscard]] std::string type() const override { return "hyperbolic"; }
  [[nodiscard]] std::unique_ptr<CameraModel> clone() const override;
  [[nodiscard]] const HyperbolicParams& params() const { return params_; }

  /// eps = sqrt(a^2 + b^2): half the distance between the foci.
  [[nodiscard]] double epsilon() const { return eps_; }
  /// F1 (the camera-frame origin) in the robot frame: (0, 0, eps).
  [[nodiscard]] Eigen::Vector3d viewpoint_in_robot() const { return {0.0, 0.0, eps_}; }
  /// Mirror point m(o') of a pixel, in the robot frame.
  [[nodiscard]] Eigen::Vector3d mirror_point(const Eigen::Vector2d& pixel) const;
  /// Thesis T_H in the robot frame: o = m + d e_H, d measured from the mirror.
  [[nodiscard]] Eigen::Vector3d image_to_robot(const Eigen::Vector2d& pixel, double d) const;
  /// Exact T_H^-1: robot-frame point to pixel.
  [[nodiscard]] Projection robot_to_image(const Eigen::Vector3d& o_robot) const;
  /// The inverse as printed in the thesis, rho' = o_rho / (o_rho^2 eps^2/b^2 - 1)
  /// * (o_z eps + a), o = robot-frame point, result in mirror metres. Kept
  /// only so tests and docs can show that it does not invert T_H.
  [[nodiscard]] static double printed_inverse_radius(const HyperbolicParams& p,
                                                     const Eigen::Vector3d& o_robot);
  /// The equivalent unified-model parameters (camera frame rotated by
  /// R = [[0,1,0],[1,0,0],[0,0,-1]]: p_unified = R p_hyperbolic).
  [[nodiscard]] UnifiedParams to_unified() const;

 protected:
  bool project_impl(const Eigen::Vector3d& p, Eigen::Vector2d& pixel,
                    JacobianPixelPoint* J) const override;
  bool unproject_impl(const Eigen::Vector2d& pixel, Eigen::Vector3d& bearing) const override;

 private:
  HyperbolicParams params_;
  double eps_;
};

}  // namespace aploop::camera
