// The keyframe window keeps the metric scale through repeated
// marginalisation (issue 14, the scale shrink of benchmarks.md "Keyframe
// window vs EKF"). A synthetic flight like the urban canyon's street: nearly
// constant speed along x (the accelerometer sees the scale only through small
// side and height oscillations), a slow yaw, points on two walls, noise-free
// bearings and IMU. The window (N = 8) is fed keyframes every 0.25 s for
// 10 s (33 marginalisations) with guesses built as the feeder builds them:
// the latest window state composed with the true motion since, at a wrong
// scale (the VO's, 20 % low). A window that solves its problem gets the
// truth back, whatever the guess: its path length over the last keyframes
// and its speed within 2 % of the truth. With Ceres's default first trust
// region (damping 1e-4 of the Hessian's diagonal) and 6 iterations, the
// solve stopped short along the scale, the window's weakest direction, and
// kept most of the guess's error (0.848 here; 0.812 with 3x weaker waves,
// 0.927 with 2x stronger ones): the shrink of the rendered runs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "keyframe_window.hpp"

namespace aploop::vo {
namespace {

constexpr double kG = 9.81;

struct TruthState {
  Eigen::Matrix3d R;
  Eigen::Vector3d p, v, a, omega;  // a: world acceleration, omega: body rate
};

// The street flight: 3 m/s along x, 3 cm side and 1.5 cm height waves
// (accelerations below 0.07 m/s^2), yaw oscillating by 0.1 rad.
TruthState street(double t) {
  TruthState s;
  const double yaw = 0.1 * std::sin(0.7 * t), yaw_rate = 0.07 * std::cos(0.7 * t);
  s.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.omega = Eigen::Vector3d(0, 0, yaw_rate);
  s.p = Eigen::Vector3d(3 * t, 0.03 * std::sin(1.5 * t), 1.5 + 0.015 * std::sin(2 * t));
  s.v = Eigen::Vector3d(3, 0.045 * std::cos(1.5 * t), 0.03 * std::cos(2 * t));
  s.a = Eigen::Vector3d(0, -0.0675 * std::sin(1.5 * t), -0.06 * std::sin(2 * t));
  return s;
}

std::vector<ImuSample> street_imu(double duration) {
  std::vector<ImuSample> imu;
  for (int k = 0; k <= static_cast<int>(duration * 200) + 2; ++k) {
    const double t = k / 200.0;
    const TruthState s = street(t);
    imu.push_back({t, s.omega, s.R.transpose() * (s.a + Eigen::Vector3d(0, 0, kG))});
  }
  return imu;
}

std::vector<Eigen::Vector3d> street_walls(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-5, 40), z(0, 6), side(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double pz = z(rng);
    const int py = side(rng) < 0.5 ? -5 : 5;
    const double px = x(rng);
    pts.emplace_back(px, py, pz);
  }
  return pts;
}

// Path length of the window's keyframes over the truth's at the same stamps.
double window_scale(const KeyframeWindow& w) {
  double est = 0, truth = 0;
  for (std::size_t k = 1; k < w.size(); ++k) {
    est += (w.state(k).p - w.state(k - 1).p).norm();
    truth += (street(w.stamp(k)).p - street(w.stamp(k - 1)).p).norm();
  }
  return est / truth;
}

// Feeds the street flight to a window with guesses at `guess_scale` and
// returns the window's scale at the end.
double street_window_scale(double guess_scale, const WindowOptions& options, double* speed_ratio) {
  Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();
  T_body_cam.translation() = Eigen::Vector3d(0.05, 0, 0.02);
  KeyframeWindow w(T_body_cam, Eigen::Vector3d(0, 0, -kG), options);
  const double duration = 10.0, step = 0.25;
  const auto imu = street_imu(duration);
  const auto walls = street_walls(400);
  double t_last = 0;
  for (int k = 0; k * step <= duration + 1e-9; ++k) {
    const double t = k * step;
    const TruthState s = street(t);
    // The guess, as the feeder makes it: the latest window state and the
    // true motion since its keyframe at the wrong scale.
    NavState guess;
    Eigen::Isometry3d T_world_guess = Eigen::Isometry3d::Identity();
    if (w.empty()) {
      guess.R = s.R;
      guess.p = s.p;
      guess.v = guess_scale * s.v;
    } else {
      const NavState last = w.latest();
      const TruthState sl = street(t_last);
      guess.R = last.R * sl.R.transpose() * s.R;
      guess.p = last.p + last.R * (guess_scale * (sl.R.transpose() * (s.p - sl.p)));
      guess.v = last.v + guess_scale * (s.v - sl.v);
      guess.bg = last.bg;
      guess.ba = last.ba;
    }
    T_world_guess.linear() = guess.R;
    T_world_guess.translation() = guess.p;
    std::vector<KeyframeObservation> obs;
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const Eigen::Vector3d body = s.R.transpose() * (walls[i] - s.p);
      const Eigen::Vector3d cam = T_body_cam.inverse() * body;
      if (cam.norm() > 12) continue;
      KeyframeObservation o;
      o.track_id = static_cast<std::int32_t>(i);
      o.bearing = cam.normalized();
      // The VO's point: the true one relative to this body, at the wrong scale.
      o.point_world = T_world_guess * (guess_scale * body);
      obs.push_back(o);
    }
    w.add(t, guess, obs, imu);
    t_last = t;
  }
  EXPECT_GT(w.marginalised(), 30u);
  if (speed_ratio != nullptr) *speed_ratio = w.latest().v.norm() / street(t_last).v.norm();
  return window_scale(w);
}

TEST(KeyframeWindowScale, RepeatedMarginalisationKeepsTheTrueScale) {
  double speed = 0;
  const double scale = street_window_scale(1.0, WindowOptions{}, &speed);
  std::cout << "  guess at the true scale: window scale " << scale << ", speed ratio " << speed
            << "\n";
  EXPECT_NEAR(scale, 1.0, 0.02);
  EXPECT_NEAR(speed, 1.0, 0.02);
}

TEST(KeyframeWindowScale, SolveRecoversTheScaleFromAGuess20PercentLow) {
  double speed = 0;
  const double scale = street_window_scale(0.8, WindowOptions{}, &speed);
  std::cout << "  guess 20 % low: window scale " << scale << ", speed ratio " << speed << "\n";
  EXPECT_NEAR(scale, 1.0, 0.02);
  EXPECT_NEAR(speed, 1.0, 0.02);
}

}  // namespace
}  // namespace aploop::vo
