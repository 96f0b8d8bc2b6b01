#pragma once
// Fitting the thesis's hyperbolic-mirror model to another camera: for the
// thesis's mismatch experiment (images from the polynomial camera, odometry
// assuming the hyperbolic mirror). The hyperbolic model is the unified model
// with xi = a / eps and f = b^2 / (s eps) (see hyperbolic.hpp), so only
// (xi, f) are observable; b is kept at the given value and a, s follow.

#include <string>

#include "aploop/camera/camera_model.hpp"
#include "aploop/camera/hyperbolic.hpp"

namespace aploop::camera {

struct HyperbolicFit {
  HyperbolicParams params;
  double rms_px = 0.0;  ///< Reprojection RMS over the samples [px].
  double max_px = 0.0;  ///< Worst sample [px].
  int samples = 0;
};

/// Least-squares fit (grid search, then Levenberg-Marquardt on xi and log f)
/// of a hyperbolic camera that reprojects `target`'s bearings onto the same
/// pixels. Centre, size and mask come from `target`'s annulus (required).
/// The bearings must be in the hyperbolic model's axes (true for the
/// polynomial model, which shares OCamCalib's). Throws Error without annulus.
HyperbolicFit fit_hyperbolic(const CameraModel& target, double b = 0.018);

}  // namespace aploop::camera
