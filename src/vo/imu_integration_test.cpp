// SO(3) maps, gyro integration and static alignment against known answers.
#include "aploop/vo/imu_integration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::vo {
namespace {

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return so3::log(a.conjugate() * b).norm();
}

TEST(ImuIntegration, ExpLogRoundTripAndRightJacobian) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (double scale : {1e-12, 1e-7, 1e-3, 0.5, 2.0, 3.1}) {
    for (int k = 0; k < 5; ++k) {
      // Named draws in x86-64 GCC's order (the last argument first): a call's
      // argument order is unspecified (docs/development.md, "Raspberry Pi").
      const double z = n01(rng), y = n01(rng), x = n01(rng);
      Eigen::Vector3d phi(x, y, z);
      phi *= scale / phi.norm();
      EXPECT_LT((so3::log(so3::exp_quaternion(phi)) - phi).norm(), 1e-12 * std::max(1.0, scale))
          << scale;
      const Eigen::Matrix3d R = so3::exp_quaternion(phi).toRotationMatrix();
      EXPECT_LT((R - Eigen::AngleAxisd(scale, phi / scale).toRotationMatrix()).norm(), 1e-12);
      // Jr by central differences of Log(Exp(phi)^T Exp(phi + d)).
      const double h = 1e-6;
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(j);
        J.col(j) = (so3::log(so3::exp_quaternion(phi).conjugate() * so3::exp_quaternion(phi + d)) -
                    so3::log(so3::exp_quaternion(phi).conjugate() * so3::exp_quaternion(phi - d))) /
                   (2 * h);
      }
      EXPECT_LT((J - so3::right_jacobian(phi)).norm(), 1e-8) << scale;
    }
  }
  const Eigen::Vector3d a(1, 2, 3), b(-0.5, 0.1, 2);
  EXPECT_LT((so3::hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(ImuIntegration, ConstantRateIsExactIncludingHeldEnds) {
  const Eigen::Vector3d w(0.3, -1.2, 0.7), bias(0.01, 0.02, -0.03);
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 20; ++k) samples.push_back({1.0 + 0.005 * k, w + bias, {0, 0, 9.81}});
  // t0 before the first sample and t1 after the last: the rate is held.
  const Eigen::Quaterniond q = integrate_rotation(samples, 0.98, 1.13, bias);
  EXPECT_LT(angle_between(q, so3::exp_quaternion(w * 0.15)), 1e-12);
  EXPECT_LT(angle_between(integrate_rotation(samples, 1.0123, 1.0123, bias),
                          Eigen::Quaterniond::Identity()),
            1e-15);
  EXPECT_THROW(integrate_rotation(samples, 1.1, 1.0), Error);
  EXPECT_THROW(integrate_rotation({}, 0.0, 1.0), Error);
}

TEST(ImuIntegration, LinearRateBetweenSamplesAndNonFiniteSkipped) {
  // Rate about a fixed axis growing linearly: the angle is the integral.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.01 * k;
    samples.push_back({t, axis * (2.0 + 30.0 * t), Eigen::Vector3d::Zero()});
  }
  samples.insert(samples.begin() + 4, ImuSample{0.035, Eigen::Vector3d::Constant(std::nan("")),
                                                Eigen::Vector3d::Zero()});
  const double t0 = 0.013, t1 = 0.087;
  const double angle = 2.0 * (t1 - t0) + 15.0 * (t1 * t1 - t0 * t0);
  EXPECT_LT(angle_between(integrate_rotation(samples, t0, t1), so3::exp_quaternion(axis * angle)),
            1e-12);
}

TEST(ImuIntegration, ReproducesTheSimulatedFlightBetweenFrames) {
  const auto spec = sim::make_scene("office", sim::Preset::kFull, 4, false);
  const sim::FlightTrajectory traj(spec.design, spec.duration);
  const auto sim_imu = sim::synthesize_imu(traj, 200.0, sim::ImuNoise::none(), 2);
  const Eigen::Vector3d bias(0.004, -0.003, 0.006);
  std::vector<ImuSample> imu;
  for (const auto& m : sim_imu) imu.push_back({m.t, m.gyro + bias, m.accel});
  double worst = 0;
  for (double t0 = 1.0021; t0 + 0.05 < spec.duration; t0 += 0.5) {
    const double t1 = t0 + 0.05;  // one 20 Hz frame interval, off the IMU grid
    const Eigen::Quaterniond truth(traj.attitude(t0).transpose() * traj.attitude(t1));
    worst = std::max(worst, angle_between(integrate_rotation(imu, t0, t1, bias), truth));
  }
  std::printf("[ figures  ] gyro prior over 50 ms, worst error %.2e rad\n", worst);
  EXPECT_LT(worst, 2e-5);
}

TEST(ImuAlignment, RollAndPitchFromGravityYawZero) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  const Eigen::Vector3d gyro_bias(0.01, -0.02, 0.005);
  std::vector<ImuSample> samples;
  for (int k = 0; k < 400; ++k) {
    ImuSample s;
    s.t = 0.005 * k;
    // Named draws in x86-64's order (z first), as above.
    const double az = n01(rng), ay = n01(rng), ax = n01(rng);
    s.accel = R.transpose() * Eigen::Vector3d(0, 0, 9.81) + 0.05 * Eigen::Vector3d(ax, ay, az);
    const double gz = n01(rng), gy = n01(rng), gx = n01(rng);
    s.gyro = gyro_bias + 0.001 * Eigen::Vector3d(gx, gy, gz);
    samples.push_back(s);
  }
  samples[7].accel.x() = std::numeric_limits<double>::infinity();  // skipped
  const StaticAlignment a = align_static(samples);
  EXPECT_EQ(a.used, 399u);
  const Eigen::Matrix3d Re = a.q_world_body.toRotationMatrix();
  // Same up axis in the body, heading along world x (yaw 0).
  EXPECT_LT((Re.transpose().col(2) - R.transpose().col(2)).norm(), 1e-2);
  const Eigen::Vector3d x_world = Re.col(0);
  EXPECT_NEAR(std::atan2(x_world.y(), x_world.x()), 0.0, 1e-12);
  EXPECT_NEAR(std::asin(-Re(2, 0)), -0.2, 5e-3);           // pitch
  EXPECT_NEAR(std::atan2(Re(2, 1), Re(2, 2)), 0.1, 5e-3);  // roll
  EXPECT_LT((a.gyro_bias - gyro_bias).norm(), 3e-4);
  EXPECT_LT(a.accel_spread, 0.2);
  std::vector<ImuSample> falling(3);
  EXPECT_THROW(align_static(falling), Error);
}

}  // namespace
}  // namespace aploop::vo
