#include "aploop/vo/imu_integration.hpp"

#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"

namespace aploop::vo {

Eigen::Quaterniond integrate_rotation(std::span<const ImuSample> samples, double t0, double t1,
                                      const Eigen::Vector3d& gyro_bias) {
  require(std::isfinite(t0) && std::isfinite(t1) && t1 >= t0,
          "integrate_rotation: needs finite t0 <= t1");
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  // Integrates the rate that is linear from (ta, wa) to (tb, wb) over the
  // part of [ta, tb] inside [t0, t1]: the midpoint rate of a linear profile
  // is exact for the integral of the rate, and the rotation of one short
  // piece is its exponential.
  auto piece = [&](double ta, const Eigen::Vector3d& wa, double tb, const Eigen::Vector3d& wb) {
    const double lo = std::max(ta, t0), hi = std::min(tb, t1);
    if (!(hi > lo)) return;
    const double span = tb - ta;
    auto rate = [&](double t) -> Eigen::Vector3d {
      if (!(span > 0)) return wa;
      return wa + (t - ta) / span * (wb - wa);
    };
    q = q * so3::exp_quaternion((rate(0.5 * (lo + hi)) - gyro_bias) * (hi - lo));
  };
  const ImuSample* prev = nullptr;
  for (const ImuSample& s : samples) {
    if (!s.finite()) continue;
    if (prev == nullptr) {
      piece(t0, s.gyro, s.t, s.gyro);  // held before the first sample
    } else {
      if (!(s.t > prev->t)) continue;
      piece(prev->t, prev->gyro, s.t, s.gyro);
    }
    prev = &s;
    if (s.t >= t1) break;
  }
  require(prev != nullptr, "integrate_rotation: no finite IMU sample");
  piece(prev->t, prev->gyro, t1, prev->gyro);  // held after the last sample
  return q.normalized();
}

StaticAlignment align_static(std::span<const ImuSample> samples) {
  StaticAlignment out;
  Eigen::Vector3d sum_a = Eigen::Vector3d::Zero(), sum_g = Eigen::Vector3d::Zero();
  for (const ImuSample& s : samples) {
    if (!s.finite()) continue;
    sum_a += s.accel;
    sum_g += s.gyro;
    ++out.used;
  }
  require(out.used > 0, "align_static: no finite IMU sample");
  const double n = static_cast<double>(out.used);
  out.mean_accel = sum_a / n;
  out.gyro_bias = sum_g / n;
  const double f = out.mean_accel.norm();
  require(f > 1.0, "align_static: mean specific force below 1 m/s^2, no gravity direction");
  double spread = 0;
  for (const ImuSample& s : samples) {
    if (s.finite()) spread += std::pow(s.accel.norm() - f, 2);
  }
  out.accel_spread = std::sqrt(spread / n);
  // At rest the accelerometer measures R^T (0, 0, g): the world's up axis in
  // the body. With R = Rz(0) Ry(pitch) Rx(roll), R^T e_z = (-sin pitch,
  // cos pitch sin roll, cos pitch cos roll).
  const Eigen::Vector3d u = out.mean_accel / f;
  const double roll = std::atan2(u.y(), u.z());
  const double pitch = std::atan2(-u.x(), std::hypot(u.y(), u.z()));
  out.q_world_body = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return out;
}

}  // namespace aploop::vo
