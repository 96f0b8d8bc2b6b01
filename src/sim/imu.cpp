#include "aploop/sim/imu.hpp"

#include <cmath>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::sim {

std::string ImuNoise::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("gyro_noise_density", gyro_noise_density);
  v.non_negative("gyro_random_walk", gyro_random_walk);
  v.non_negative("accel_noise_density", accel_noise_density);
  v.non_negative("accel_random_walk", accel_random_walk);
  v.non_negative("gyro_bias_sigma", gyro_bias_sigma);
  v.non_negative("accel_bias_sigma", accel_bias_sigma);
  return v.message();
}

ImuNoise ImuNoise::none() { return {0, 0, 0, 0, 0, 0}; }

std::vector<ImuSample> synthesize_imu(const FlightTrajectory& traj, double rate_hz,
                                      const ImuNoise& noise, unsigned seed) {
  require_valid(noise.validate());
  require(rate_hz > 0.0 && std::isfinite(rate_hz), "imu: rate must be > 0");
  std::mt19937_64 gyro_rng(seed), accel_rng(seed + 1u);
  std::normal_distribution<double> n01;
  // Named draws, z first: the order of constructor arguments is unspecified
  // and this is x86-64 GCC's (docs/development.md, "Raspberry Pi"), so one
  // seed gives the same IMU noise on a Pi.
  auto draw3 = [&](std::mt19937_64& rng) -> Eigen::Vector3d {
    const double z = n01(rng), y = n01(rng), x = n01(rng);
    return {x, y, z};
  };
  auto gvec = [&]() { return draw3(gyro_rng); };
  auto avec = [&]() { return draw3(accel_rng); };
  const double dt = 1.0 / rate_hz;
  Eigen::Vector3d bg = noise.gyro_bias_sigma * gvec(), ba = noise.accel_bias_sigma * avec();
  const Eigen::Vector3d g(0, 0, -kGravity);
  const auto n = static_cast<std::size_t>(std::floor(traj.duration() * rate_hz + 1e-9)) + 1;
  std::vector<ImuSample> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k * dt;
    const FlightState s = traj.state(t);
    const Eigen::Matrix3d R = s.T_world_body.linear();
    ImuSample m;
    m.t = t;
    m.gyro_bias = bg;
    m.accel_bias = ba;
    // Discrete white noise: sigma_d = sigma_c / sqrt(dt) (Kalibr IMU model).
    m.gyro = s.angular_velocity_body + bg + noise.gyro_noise_density / std::sqrt(dt) * gvec();
    m.accel = R.transpose() * (s.acceleration_world - g) + ba +
              noise.accel_noise_density / std::sqrt(dt) * avec();
    out.push_back(m);
    // Bias random walk: b += sigma_rw sqrt(dt) N(0, 1).
    bg += noise.gyro_random_walk * std::sqrt(dt) * gvec();
    ba += noise.accel_random_walk * std::sqrt(dt) * avec();
  }
  return out;
}

}  // namespace aploop::sim
