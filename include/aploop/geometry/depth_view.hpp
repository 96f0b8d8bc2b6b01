#pragma once
// What one organized view saw: per pixel the depth along the optical axis
// and the object that owns the pixel. It answers for any 3-D point whether
// the sensor saw it free (in front of the measured surface), on a surface,
// hidden behind an object (occluded: unknown space, owned by that object) or
// not at all (outside the image, or a pixel without depth).
//
// The projection is fitted to the organized cloud itself (normalised DLT, Hartley &
// Zisserman 2003, ch. 7, on the pixel grid <-> point pairs), so no
// camera file is needed and any frame convention works; a cloud that is not
// a pinhole projection (residual above 1 px) gives no view.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "aploop/geometry/cloud.hpp"

namespace aploop::geometry {

enum class Seen : std::uint8_t { kFree, kSurface, kHidden, kUnseen };

struct Probe {
  Seen seen = Seen::kUnseen;
  std::uint32_t label = 0;  ///< Label of the pixel (surface or occluder), 0 if none.
  float behind = 0;         ///< Depth behind the measured surface [m] (kHidden).
};

/// What a view measured along the line of sight through a point.
struct Measured {
  double point_depth = 0;    ///< The point's own depth in this view [m].
  double surface_depth = 0;  ///< The measured depth of the pixel it projects to [m].
  std::uint32_t label = 0;   ///< That pixel's owner.
  Eigen::Vector3f surface;   ///< The point moved along this view's ray to surface_depth.
};

class DepthView {
 public:
  /// Fits the projection of an organized cloud; nullopt when it is not one.
  static std::optional<DepthView> fit(const Cloud& cloud);

  /// `margin` [m]: depth band around the measured surface counted as surface.
  [[nodiscard]] Probe probe(const Eigen::Vector3f& p, float margin) const;
  /// The measured surface on this view's ray through `p` (nearest pixel);
  /// nullopt outside the image, behind the camera or without depth.
  [[nodiscard]] std::optional<Measured> measure(const Eigen::Vector3f& p) const;
  /// Relabels the pixels (after segmentation); `labels` is per cloud point.
  void set_labels(const Cloud& cloud, const std::vector<std::uint32_t>& labels);
  [[nodiscard]] double rms_pixels() const { return rms_; }
  /// Pixel (u, v) and depth of a point, nullopt behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector3d> project(const Eigen::Vector3f& p) const;
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  Eigen::Matrix<double, 3, 4> P_;  ///< Row 3 scaled so that it gives the depth [m].
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();  ///< Camera centre (null space of P_).
  int width_ = 0, height_ = 0;
  double rms_ = 0;
  std::vector<float> depth_;          ///< NaN where the pixel has no point.
  std::vector<std::uint32_t> label_;  ///< Owner label per pixel.
};

}  // namespace aploop::geometry
