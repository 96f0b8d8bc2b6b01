#include "aploop/robot/flight_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "aploop/core/error.hpp"

namespace aploop::robot {
namespace {

// The true position at t, or nothing outside the truth's span.
std::optional<Eigen::Vector3d> position_at(const eval::Trajectory& truth, double t) {
  const auto& s = truth.stamps;
  if (t < s.front() || t > s.back()) return std::nullopt;
  const auto it = std::upper_bound(s.begin(), s.end(), t);
  const std::size_t j =
      std::min<std::size_t>(static_cast<std::size_t>(it - s.begin()), s.size() - 1);
  const std::size_t i = j == 0 ? 0 : j - 1;
  const double span = s[j] - s[i];
  const double a = span > 0 ? (t - s[i]) / span : 0.0;
  return (1 - a) * truth.poses[i].translation() + a * truth.poses[j].translation();
}

struct Errors {
  std::size_t n = 0;
  double rmse = 0, max = 0;
};

Errors against_truth(const eval::Trajectory& truth, const eval::Trajectory& other) {
  Errors e;
  double sq = 0;
  for (std::size_t k = 0; k < other.size(); ++k) {
    const auto p = position_at(truth, other.stamps[k]);
    if (!p) continue;
    const double d = (other.poses[k].translation() - *p).norm();
    sq += d * d;
    e.max = std::max(e.max, d);
    ++e.n;
  }
  e.rmse = e.n ? std::sqrt(sq / static_cast<double>(e.n)) : 0.0;
  return e;
}

}  // namespace

FlightMetrics flight_metrics(const eval::Trajectory& truth, const eval::Trajectory& intended,
                             const eval::Trajectory& estimate) {
  require(truth.size() >= 2, "flight metrics: the truth has fewer than two poses");
  FlightMetrics m;
  const Errors track = against_truth(truth, intended);
  m.tracking_samples = track.n;
  m.tracking_rmse_m = track.rmse;
  m.tracking_max_m = track.max;
  const Errors est = against_truth(truth, estimate);
  m.estimate_samples = est.n;
  m.estimate_rmse_m = est.rmse;
  m.estimate_max_m = est.max;
  m.landing_error_m = (truth.poses.back().translation() - truth.poses.front().translation()).norm();
  if (!estimate.empty()) {
    // The estimate's last pose against the truth then (or the truth's end).
    const double t = std::min(estimate.stamps.back(), truth.stamps.back());
    const auto p = position_at(truth, t);
    if (p) m.landing_estimate_error_m = (estimate.poses.back().translation() - *p).norm();
  }
  m.flown_m = truth.path_length();
  return m;
}

std::string format_flight_metrics(const FlightMetrics& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "flown: %.2f m (true path)\n"
                "tracking (true vs intended, %zu setpoints): RMSE %.3f m, max %.3f m\n"
                "landing: true end %.3f m from the true start; estimate %.3f m from the truth\n"
                "estimate vs truth (%zu poses): RMSE %.3f m, max %.3f m\n",
                m.flown_m, m.tracking_samples, m.tracking_rmse_m, m.tracking_max_m,
                m.landing_error_m, m.landing_estimate_error_m, m.estimate_samples,
                m.estimate_rmse_m, m.estimate_max_m);
  return buf;
}

}  // namespace aploop::robot
