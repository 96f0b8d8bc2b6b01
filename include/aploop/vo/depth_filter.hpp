#pragma once
// Per-feature depth filter (spec vo.md, "depth filter update"): a Gaussian in
// inverse depth along the feature's anchor bearing, updated from two-view
// triangulations (new features) and from the motion-and-depth solution
// (tracked features), with an outlier test so a feature whose measurements
// keep disagreeing is dropped rather than averaged in.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>

namespace aploop::vo {

struct DepthFilterOptions {
  double angle_sigma_rad = 0.004;  ///< Bearing noise (about 1 px on the 480 px mirror).
  double min_parallax_deg = 2.0;   ///< Below this a triangulation is not used.
  double outlier_sigmas = 3.0;     ///< Innovation gate.
  int max_outlier_votes = 3;       ///< Consecutive gated measurements before a drop.
  double converged_ratio = 0.1;    ///< sigma(rho) / rho below this: converged.
  /// Measurements from the sliding window reuse the same pixels frame after
  /// frame; their variance is multiplied by this to avoid overconfidence.
  double window_correlation = 3.0;
  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "depth_filter") const;
};

struct DepthEstimate {
  double rho = 1.0;       ///< Inverse depth [1 / VO unit].
  double variance = 1e6;  ///< Of rho; 1e6 = unknown.
  int updates = 0;
  int outlier_votes = 0;
  [[nodiscard]] bool initialised() const { return updates > 0; }
};

struct InverseDepth {
  double rho = 0, variance = 0, parallax_deg = 0;
};

enum class DepthUpdate { fused, gated, outlier };

class DepthFilter {
 public:
  explicit DepthFilter(const DepthFilterOptions& options);

  /// Triangulates the anchor ray against a ray from another frame (both unit
  /// bearings in their camera frames). Empty when the rays do not meet in
  /// front of both cameras or the parallax is below min_parallax_deg. The
  /// variance follows from the bearing noise: sigma_d = r sigma / sin(beta)
  /// (r: range from the second camera, beta: parallax), sigma_rho = sigma_d / d^2.
  [[nodiscard]] std::optional<InverseDepth> triangulate(const Eigen::Isometry3d& T_world_anchor,
                                                        const Eigen::Vector3d& anchor_bearing,
                                                        const Eigen::Isometry3d& T_world_other,
                                                        const Eigen::Vector3d& bearing) const;

  /// Fuses a measurement (rho, variance) into `estimate`: Gaussian product
  /// when it passes the gate, else an outlier vote; `outlier` once votes
  /// reach max_outlier_votes (the caller drops the feature).
  DepthUpdate fuse(DepthEstimate& estimate, double rho, double variance) const;

  [[nodiscard]] bool converged(const DepthEstimate& estimate) const;
  [[nodiscard]] const DepthFilterOptions& options() const { return options_; }

 private:
  DepthFilterOptions options_;
};

}  // namespace aploop::vo
