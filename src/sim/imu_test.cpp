// IMU synthesis: integrating the noise-free IMU reproduces the trajectory;
// the noise and bias statistics are the configured ones; one generator per
// sensor.
#include "aploop/sim/imu.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::sim {
namespace {

// Strapdown integration with trapezoidal rates and specific forces.
// Returns the worst position error [m].
double integrate_and_compare(const std::string& scene, Preset preset, double rate, double max_pos,
                             double max_rot_deg) {
  const auto spec = make_scene(scene, preset, 4, false);
  const FlightTrajectory traj(spec.design, spec.duration);
  const auto imu = synthesize_imu(traj, rate, ImuNoise::none(), 9);
  EXPECT_GT(imu.size(), 100u);
  FlightState s0 = traj.state(0);
  Eigen::Matrix3d R = s0.T_world_body.linear();
  Eigen::Vector3d p = s0.T_world_body.translation(), v = s0.velocity_world;
  const Eigen::Vector3d g(0, 0, -kGravity);
  double worst_p = 0, worst_r = 0;
  for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = imu[k + 1].t - imu[k].t;
    const Eigen::Matrix3d R1 = R * so3::exp(0.5 * (imu[k].gyro + imu[k + 1].gyro) * dt);
    const Eigen::Vector3d a = 0.5 * (R * imu[k].accel + R1 * imu[k + 1].accel) + g;
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R1;
    const FlightState s = traj.state(imu[k + 1].t);
    worst_p = std::max(worst_p, (p - s.T_world_body.translation()).norm());
    worst_r = std::max(
        worst_r, Eigen::AngleAxisd(s.T_world_body.linear().transpose() * R).angle() * 180 / M_PI);
  }
  EXPECT_LT(worst_p, max_pos) << scene;
  EXPECT_LT(worst_r, max_rot_deg) << scene;
  return worst_p;
}

TEST(Imu, NoiseFreeIntegrationReproducesTheTrajectory) {
  // At 200 Hz the discrete integration itself limits the agreement; at
  // 2 kHz the error shrinks by ~(10)^2, showing that what remains is the
  // integrator's, not an inconsistency between IMU and trajectory.
  const double e200 =
      integrate_and_compare("square-heading", Preset::kFull, 200.0, 0.02, 0.05);  // 22 s
  const double e2000 = integrate_and_compare("square-heading", Preset::kFull, 2000.0, 2e-4, 0.001);
  EXPECT_LT(e2000, e200 / 30.0);
  integrate_and_compare("circle-heading", Preset::kFull, 200.0, 0.02, 0.05);  // 15 s
  integrate_and_compare("urban-canyon", Preset::kShort, 200.0, 0.01, 0.05);
  integrate_and_compare("office", Preset::kFull, 200.0, 0.05, 0.1);  // 38.4 s
}

TEST(Imu, HoveringMeasuresGravityOnly) {
  const FlightTrajectory hover([](double) { return Waypoint{{0, 0, 1}, 0.3}; }, 2.0);
  const auto imu = synthesize_imu(hover, 200.0, ImuNoise::none(), 1);
  for (const auto& m : imu) {
    EXPECT_LT((m.accel - Eigen::Vector3d(0, 0, kGravity)).norm(), 1e-9);
    EXPECT_LT(m.gyro.norm(), 1e-9);
  }
  EXPECT_EQ(imu.size(), 401u);
}

TEST(Imu, NoiseAndBiasFollowTheConfiguredDensities) {
  const FlightTrajectory hover([](double) { return Waypoint{{0, 0, 1}, 0.0}; }, 100.0);
  ImuNoise noise;
  noise.gyro_bias_sigma = 0.0;
  noise.accel_bias_sigma = 0.0;
  const auto imu = synthesize_imu(hover, 200.0, noise, 5);
  // White noise: sigma_d = density * sqrt(rate).
  double sg = 0, sa = 0;
  for (const auto& m : imu) {
    sg += (m.gyro - m.gyro_bias).squaredNorm();
    sa += (m.accel - m.accel_bias - Eigen::Vector3d(0, 0, kGravity)).squaredNorm();
  }
  const double n = 3.0 * imu.size();
  EXPECT_NEAR(std::sqrt(sg / n), noise.gyro_noise_density * std::sqrt(200.0),
              0.03 * noise.gyro_noise_density * std::sqrt(200.0));
  EXPECT_NEAR(std::sqrt(sa / n), noise.accel_noise_density * std::sqrt(200.0),
              0.03 * noise.accel_noise_density * std::sqrt(200.0));
  // Bias random walk: increments have std random_walk * sqrt(dt).
  double dg = 0;
  for (std::size_t k = 1; k < imu.size(); ++k)
    dg += (imu[k].gyro_bias - imu[k - 1].gyro_bias).squaredNorm();
  EXPECT_NEAR(std::sqrt(dg / (3.0 * (imu.size() - 1))), noise.gyro_random_walk * std::sqrt(0.005),
              0.03 * noise.gyro_random_walk * std::sqrt(0.005));
}

TEST(Imu, SeededAndOneGeneratorPerSensor) {
  const FlightTrajectory hover([](double) { return Waypoint{{0, 0, 1}, 0.0}; }, 1.0);
  const ImuNoise noise;
  const auto a = synthesize_imu(hover, 200.0, noise, 3);
  const auto b = synthesize_imu(hover, 200.0, noise, 3);
  const auto c = synthesize_imu(hover, 200.0, noise, 4);
  ImuNoise quiet_accel = noise;
  quiet_accel.accel_noise_density = 0;
  const auto d = synthesize_imu(hover, 200.0, quiet_accel, 3);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].gyro, b[k].gyro);
    EXPECT_EQ(a[k].accel, b[k].accel);
    EXPECT_EQ(a[k].gyro, d[k].gyro);  // the gyro stream ignores the accelerometer settings
  }
  EXPECT_NE(a[10].gyro, c[10].gyro);
  ImuNoise bad;
  bad.gyro_noise_density = -1;
  EXPECT_THROW(synthesize_imu(hover, 200.0, bad, 1), Error);
  EXPECT_THROW(synthesize_imu(hover, 0.0, noise, 1), Error);
}

}  // namespace
}  // namespace aploop::sim
