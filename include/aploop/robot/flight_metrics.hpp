#pragma once
// The figures of a closed-loop flight from its recorded trajectories (the
// `truth`, `intended` and `estimate` recorders of a simulated robot file):
// path tracking of the true position against the controller's setpoints,
// landing error (true end against true start, and the estimate against the
// truth at the end) and the estimate's RMSE against the truth. The truth is
// interpolated linearly (in position) at the other trajectories' stamps.

#include <cstddef>
#include <string>

#include "aploop/eval/trajectory.hpp"

namespace aploop::robot {

struct FlightMetrics {
  std::size_t tracking_samples = 0;  ///< Setpoints inside the truth's time span.
  double tracking_rmse_m = 0, tracking_max_m = 0;
  double landing_error_m = 0;           ///< True end position - true start position.
  double landing_estimate_error_m = 0;  ///< Estimated - true position at the estimate's end.
  std::size_t estimate_samples = 0;
  double estimate_rmse_m = 0, estimate_max_m = 0;
  double flown_m = 0;  ///< Length of the true path.
};

/// Throws Error when the truth has fewer than two poses; an empty intended
/// or estimate trajectory leaves its figures at 0.
FlightMetrics flight_metrics(const eval::Trajectory& truth, const eval::Trajectory& intended,
                             const eval::Trajectory& estimate);
/// A few lines of text, one figure per line.
std::string format_flight_metrics(const FlightMetrics& m);

}  // namespace aploop::robot
