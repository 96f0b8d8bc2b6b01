#include "aploop/sim/imu.hpp"

#include <cmath>
#include <random>

#include "aploop/core/error.hpp"

namespace aploop::sim {

std::string ImuNoise::validate() const {
  const double values[] = {gyro_noise_density, gyro_random_walk, accel_noise_density,
                           accel_random_walk,  gyro_bias_sigma,  accel_bias_sigma};
  const char* names[] = {"gyro_noise_density", "gyro_random_walk", "accel_noise_density",
                         "accel_random_walk",  "gyro_bias_sigma",  "accel_bias_sigma"};
  for (int i = 0; i < 6; ++i) {
    if (!(values[i] >= 0.0) || !std::isfinite(values[i]))
      return std::string("imu.") + names[i] + " must be >= 0";
  }
  return {};
}

ImuNoise ImuNoise::none() { return {0, 0, 0, 0, 0, 0}; }

std::vector<ImuSample> synthesize_imu(const FlightTrajectory& traj, double rate_hz,
                                      const ImuNoise& noise, unsigned seed) {
  const std::string problem = noise.validate();
  require(problem.empty(), "imu: " + problem);
  require(rate_hz > 0.0 && std::isfinite(rate_hz), "imu: rate must be > 0");
  std::mt19937_64 gyro_rng(seed), accel_rng(seed + 1u);
  std::normal_distribution<double> n01;
  auto gvec = [&]() { return Eigen::Vector3d(n01(gyro_rng), n01(gyro_rng), n01(gyro_rng)); };
  auto avec = [&]() { return Eigen::Vector3d(n01(accel_rng), n01(accel_rng), n01(accel_rng)); };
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
