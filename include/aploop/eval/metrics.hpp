#pragma once
// Trajectory metrics: ATE RMSE after alignment, RPE over distance segments
// (as in the KITTI odometry benchmark, Geiger et al. 2012, and Sturm et al.
// 2012), final displacement (the thesis's cumulative error), drift and
// scale error.

#include <string>
#include <string_view>
#include <vector>

#include "aploop/eval/alignment.hpp"
#include "aploop/eval/trajectory.hpp"

namespace aploop::eval {

struct EvalOptions {
  Alignment alignment = Alignment::se3;  ///< How the estimate is aligned for ATE and RPE.
  double max_time_difference = 0.02;     ///< Association tolerance [s].
  double time_offset = 0.0;              ///< Added to estimate stamps [s].
  /// RPE segment lengths as fractions of the ground-truth path length.
  std::vector<double> rpe_fractions = {0.1, 0.2, 0.3, 0.4, 0.5};
  [[nodiscard]] std::string validate(std::string_view owner = "eval") const;
};

struct RpeSegment {
  double length_m = 0;            ///< Segment length along the ground truth.
  std::size_t count = 0;          ///< Number of segments evaluated.
  double trans_rmse_m = 0;        ///< RMSE of the relative translation error.
  double trans_mean_percent = 0;  ///< Mean translation error / segment length.
  double rot_mean_deg = 0;        ///< Mean relative rotation error.
};

enum class EvalStatus { ok, too_few_matches };

struct EvalResult {
  EvalStatus status = EvalStatus::ok;
  std::string message;
  Alignment alignment = Alignment::se3;
  std::size_t matched = 0;  ///< Associated pose pairs.
  Similarity transform;     ///< estimate -> ground truth.
  double ate_rmse_m = 0, ate_mean_m = 0, ate_median_m = 0, ate_max_m = 0;
  double path_length_m = 0;  ///< Ground truth over the matched poses.
  /// End-point distance with the estimate aligned at its first pose (SE(3);
  /// with the Sim(3) scale for sim3): the cumulative error since the start.
  double final_displacement_m = 0;
  double final_displacement_global_m = 0;  ///< End-point distance after the global alignment.
  double drift_percent = 0;                ///< final_displacement / path length * 100.
  double scale = 1;                        ///< Scale of the alignment (1 unless sim3).
  double scale_error_percent = 0;          ///< |1 - s| * 100 of a Sim(3) fit, for any alignment.
  std::vector<RpeSegment> rpe;
  // Per matched pose, for plots.
  std::vector<double> stamps, distance_m, error_m;
  Points gt_positions, est_positions;  ///< est aligned into the ground-truth frame.
};

/// Associates, aligns and computes every figure. Throws Error for invalid
/// options; too few matched poses give status too_few_matches.
EvalResult evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& options);

}  // namespace aploop::eval
