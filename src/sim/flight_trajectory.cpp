#include "aploop/sim/flight_trajectory.hpp"

#include <cmath>

#include "aploop/core/error.hpp"

namespace aploop::sim {

namespace {
constexpr int kDegree = 5;
constexpr int kHalf = 3;  // support of the centred quintic basis: [-3, 3]
}  // namespace

FlightTrajectory::FlightTrajectory(const PathDesign& design, double duration, double knot_dt)
    : duration_(duration), dt_(knot_dt) {
  require(duration > 0.0 && std::isfinite(duration), "trajectory: duration must be > 0");
  require(knot_dt > 0.0 && std::isfinite(knot_dt), "trajectory: knot spacing must be > 0");
  const int pad = kHalf + 1;
  const int n = static_cast<int>(std::ceil(duration / dt_)) + 1 + 2 * pad;
  t0_ = -pad * dt_;
  points_.reserve(n);
  yaws_.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = std::clamp(t0_ + i * dt_, 0.0, duration);
    const Waypoint w = design(t);
    require(w.position.allFinite() && std::isfinite(w.yaw), "trajectory: design is not finite");
    points_.push_back(w.position);
    yaws_.push_back(w.yaw);
  }
}

// Centred cardinal B-spline of degree 5 and its derivatives:
// B(x) = 1/5! sum_j (-1)^j C(6, j) (x + 3 - j)_+^5 (de Boor, "A Practical
// Guide to Splines"), differentiated term by term.
double FlightTrajectory::basis(double x, int derivative) const {
  if (std::abs(x) >= kHalf) return 0.0;
  // Symmetry B(x) = B(-x): evaluate at x <= 0 where at most three small
  // truncated powers contribute (no cancellation of large terms).
  if (x > 0.0) return (derivative % 2 ? -1.0 : 1.0) * basis(-x, derivative);
  static constexpr double binom[7] = {1, 6, 15, 20, 15, 6, 1};
  const int power = kDegree - derivative;
  double factor = 1.0 / 120.0;
  for (int m = 0; m < derivative; ++m) factor *= (kDegree - m);
  double sum = 0.0;
  for (int j = 0; j <= kDegree + 1; ++j) {
    const double y = x + kHalf - j;
    if (y <= 0.0) continue;
    const double term = power == 0 ? 1.0 : std::pow(y, power);
    sum += (j % 2 ? -1.0 : 1.0) * binom[j] * term;
  }
  return factor * sum;
}

Eigen::Vector3d FlightTrajectory::position(double t, int derivative) const {
  const double u = (t - t0_) / dt_;
  const int centre = static_cast<int>(std::floor(u));
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const double scale = std::pow(dt_, -derivative);
  for (int i = centre - kHalf; i <= centre + kHalf + 1; ++i) {
    const int k = std::clamp(i, 0, static_cast<int>(points_.size()) - 1);
    p += points_[k] * basis(u - i, derivative);
  }
  return p * scale;
}

double FlightTrajectory::yaw(double t, int derivative) const {
  const double u = (t - t0_) / dt_;
  const int centre = static_cast<int>(std::floor(u));
  double y = 0.0;
  for (int i = centre - kHalf; i <= centre + kHalf + 1; ++i) {
    const int k = std::clamp(i, 0, static_cast<int>(yaws_.size()) - 1);
    y += yaws_[k] * basis(u - i, derivative);
  }
  return y * std::pow(dt_, -derivative);
}

Eigen::Matrix3d FlightTrajectory::attitude(double t) const {
  // Mellinger & Kumar 2011: z_b || a + g e_z; x_c = heading; y_b = z_b x x_c.
  const Eigen::Vector3d thrust = position(t, 2) + Eigen::Vector3d(0, 0, kGravity);
  const Eigen::Vector3d zb = thrust.normalized();
  const double psi = yaw(t);
  const Eigen::Vector3d xc(std::cos(psi), std::sin(psi), 0.0);
  const Eigen::Vector3d yb = zb.cross(xc).normalized();
  const Eigen::Vector3d xb = yb.cross(zb);
  Eigen::Matrix3d R;
  R << xb, yb, zb;
  return R;
}

FlightState FlightTrajectory::state(double t) const {
  FlightState s;
  s.t = t;
  s.T_world_body.linear() = attitude(t);
  s.T_world_body.translation() = position(t);
  s.velocity_world = position(t, 1);
  s.acceleration_world = position(t, 2);
  // Body rate: vee(R^T dR/dt) by a central difference of the (C^3 smooth)
  // attitude; the O(h^2) error is ~1e-9 rad/s for h = 1e-4 s.
  const double h = 1e-4;
  const Eigen::Matrix3d dR = attitude(t - h).transpose() * attitude(t + h);
  const Eigen::AngleAxisd aa(dR);
  s.angular_velocity_body = aa.axis() * aa.angle() / (2.0 * h);
  // Rotation over [t-h, t+h] expressed in the frame at t-h; rotate to t.
  s.angular_velocity_body = (attitude(t).transpose() * attitude(t - h)) * s.angular_velocity_body;
  return s;
}

double FlightTrajectory::path_length() const {
  double length = 0.0;
  Eigen::Vector3d prev = position(0.0);
  for (double t = 1e-3; t <= duration_ + 1e-12; t += 1e-3) {
    const Eigen::Vector3d p = position(t);
    length += (p - prev).norm();
    prev = p;
  }
  return length;
}

}  // namespace aploop::sim
