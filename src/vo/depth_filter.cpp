#include "aploop/vo/depth_filter.hpp"

#include <cmath>
#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string DepthFilterOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("angle_sigma_rad", angle_sigma_rad)
      .non_negative("min_parallax_deg", min_parallax_deg)
      .positive("outlier_sigmas", outlier_sigmas)
      .at_least("max_outlier_votes", max_outlier_votes, 1)
      .positive("converged_ratio", converged_ratio)
      .at_least("window_correlation", window_correlation, 1.0);
  return v.message();
}

DepthFilter::DepthFilter(const DepthFilterOptions& options) : options_(options) {
  require_valid(options.validate());
}

std::optional<InverseDepth> DepthFilter::triangulate(const Eigen::Isometry3d& T_world_anchor,
                                                     const Eigen::Vector3d& anchor_bearing,
                                                     const Eigen::Isometry3d& T_world_other,
                                                     const Eigen::Vector3d& bearing) const {
  // Closest points of the rays t_a + d a and t_o + e f (least squares in d, e).
  const Eigen::Vector3d a = T_world_anchor.linear() * anchor_bearing;
  const Eigen::Vector3d f = T_world_other.linear() * bearing;
  const Eigen::Vector3d c = T_world_other.translation() - T_world_anchor.translation();
  const double cos_beta = std::clamp(a.dot(f), -1.0, 1.0);
  const double beta = std::acos(cos_beta);
  InverseDepth out;
  out.parallax_deg = beta * 180.0 / std::numbers::pi;
  if (out.parallax_deg < options_.min_parallax_deg || c.norm() < 1e-12) return std::nullopt;
  const double denom = 1.0 - cos_beta * cos_beta;
  const double d = (a.dot(c) - cos_beta * f.dot(c)) / denom;
  const double e = (cos_beta * a.dot(c) - f.dot(c)) / denom;
  if (!(d > 0) || !(e > 0) || !std::isfinite(d)) return std::nullopt;
  const Eigen::Vector3d point = T_world_anchor.translation() + d * a;
  const double range = (point - T_world_other.translation()).norm();
  const double sigma_d = range * options_.angle_sigma_rad / std::sin(beta);
  out.rho = 1.0 / d;
  const double sigma_rho = sigma_d / (d * d);
  out.variance = sigma_rho * sigma_rho;
  return out;
}

DepthUpdate DepthFilter::fuse(DepthEstimate& estimate, double rho, double variance) const {
  if (!std::isfinite(rho) || !(variance > 0) || !std::isfinite(variance)) {
    ++estimate.outlier_votes;
  } else if (!estimate.initialised()) {
    estimate.rho = rho;
    estimate.variance = variance;
    estimate.updates = 1;
    estimate.outlier_votes = 0;
    return DepthUpdate::fused;
  } else {
    const double innovation = rho - estimate.rho;
    const double s = estimate.variance + variance;
    if (innovation * innovation <= options_.outlier_sigmas * options_.outlier_sigmas * s) {
      const double k = estimate.variance / s;
      estimate.rho += k * innovation;
      estimate.variance *= (1.0 - k);
      ++estimate.updates;
      estimate.outlier_votes = 0;
      return DepthUpdate::fused;
    }
    ++estimate.outlier_votes;
  }
  return estimate.outlier_votes >= options_.max_outlier_votes ? DepthUpdate::outlier
                                                              : DepthUpdate::gated;
}

bool DepthFilter::converged(const DepthEstimate& estimate) const {
  return estimate.initialised() && estimate.rho > 0 &&
         std::sqrt(estimate.variance) < options_.converged_ratio * estimate.rho;
}

}  // namespace aploop::vo
