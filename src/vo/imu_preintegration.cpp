#include "aploop/vo/imu_preintegration.hpp"

#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string PreintegrationNoise::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("gyro_noise_density", gyro_noise_density)
      .non_negative("accel_noise_density", accel_noise_density)
      .non_negative("gyro_random_walk", gyro_random_walk)
      .non_negative("accel_random_walk", accel_random_walk);
  return v.message();
}

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& gyro_bias,
                                     const Eigen::Vector3d& accel_bias,
                                     const PreintegrationNoise& noise)
    : noise_(noise), bg_(gyro_bias), ba_(accel_bias) {
  require_valid(noise.validate());
  require(gyro_bias.allFinite() && accel_bias.allFinite(), "preintegration: non-finite bias");
}

ImuPreintegration ImuPreintegration::between(std::span<const ImuSample> samples, double t0,
                                             double t1, const Eigen::Vector3d& gyro_bias,
                                             const Eigen::Vector3d& accel_bias,
                                             const PreintegrationNoise& noise) {
  require(std::isfinite(t0) && std::isfinite(t1) && t1 >= t0,
          "preintegration: needs finite t0 <= t1");
  ImuPreintegration pre(gyro_bias, accel_bias, noise);
  // The measurements are linear between samples; the part of [ta, tb] inside
  // [t0, t1] is one step with the mean of its two end values, which is the
  // exact mean of the linear profile.
  auto piece = [&](double ta, const ImuSample& a, double tb, const ImuSample& b) {
    const double lo = std::max(ta, t0), hi = std::min(tb, t1);
    if (!(hi > lo)) return;
    const double span = tb - ta;
    auto at = [&](double t, const Eigen::Vector3d& va, const Eigen::Vector3d& vb) {
      return span > 0 ? Eigen::Vector3d(va + (t - ta) / span * (vb - va)) : va;
    };
    const Eigen::Vector3d w = 0.5 * (at(lo, a.gyro, b.gyro) + at(hi, a.gyro, b.gyro));
    const Eigen::Vector3d f = 0.5 * (at(lo, a.accel, b.accel) + at(hi, a.accel, b.accel));
    pre.integrate(w, f, hi - lo);
  };
  const ImuSample* prev = nullptr;
  for (const ImuSample& s : samples) {
    if (!(std::isfinite(s.t) && s.gyro.allFinite() && s.accel.allFinite())) continue;
    if (prev == nullptr) {
      piece(t0, s, s.t, s);  // held before the first sample
    } else {
      if (!(s.t > prev->t)) continue;
      piece(prev->t, *prev, s.t, s);
    }
    prev = &s;
    if (s.t >= t1) break;
  }
  require(prev != nullptr, "preintegration: no finite IMU sample");
  piece(prev->t, *prev, t1, *prev);  // held after the last sample
  return pre;
}

void ImuPreintegration::integrate(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                  double dt) {
  require(std::isfinite(dt) && dt >= 0 && gyro.allFinite() && accel.allFinite(),
          "preintegration: non-finite sample or negative step");
  if (dt == 0) return;
  const Eigen::Vector3d w = gyro - bg_, a = accel - ba_;
  const Eigen::Vector3d phi = w * dt, phi_h = 0.5 * phi;
  const Eigen::Matrix3d Exp_phi = so3::exp(phi), R_h = so3::exp(phi_h);
  const Eigen::Matrix3d Jr = so3::right_jacobian(phi), Jr_h = so3::right_jacobian(phi_h);
  const Eigen::Matrix3d R_m = dR_ * R_h;  // rotation at the middle of the step
  const Eigen::Matrix3d Rm_ax = R_m * so3::hat(a);
  const double dt2 = dt * dt;

  // Error propagation (Forster eq. 59 with the midpoint rotation): with the
  // measured deltas = true ones perturbed by [dphi, dv, dp], the midpoint
  // rotation R_m is perturbed by Exp(R_h^T dphi + Jr(phi/2) dt/2 n_g).
  Matrix9d A = Matrix9d::Identity();
  A.block<3, 3>(0, 0) = Exp_phi.transpose();
  A.block<3, 3>(3, 0) = -Rm_ax * R_h.transpose() * dt;
  A.block<3, 3>(6, 0) = -0.5 * Rm_ax * R_h.transpose() * dt2;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 3> Bg, Ba;
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Bg.block<3, 3>(3, 0) = -Rm_ax * Jr_h * (0.5 * dt2);
  Bg.block<3, 3>(6, 0) = -Rm_ax * Jr_h * (0.25 * dt2 * dt);
  Ba.block<3, 3>(0, 0).setZero();
  Ba.block<3, 3>(3, 0) = R_m * dt;
  Ba.block<3, 3>(6, 0) = R_m * (0.5 * dt2);
  // Discrete white noise of a sample held over dt: sigma_c^2 / dt.
  const double qg = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double qa = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  cov_ = A * cov_ * A.transpose() + qg * Bg * Bg.transpose() + qa * Ba * Ba.transpose();

  // Bias Jacobians (Forster appendix, eq. 69-70, midpoint form): the
  // midpoint acceleration R_m a changes with the gyro bias through both the
  // rotation so far and the half step.
  const Eigen::Matrix3d dRma_dbg = -Rm_ax * (R_h.transpose() * dR_dbg_ - Jr_h * (0.5 * dt));
  dp_dbg_ += dv_dbg_ * dt + 0.5 * dRma_dbg * dt2;
  dp_dba_ += dv_dba_ * dt - 0.5 * R_m * dt2;
  dv_dbg_ += dRma_dbg * dt;
  dv_dba_ -= R_m * dt;
  dR_dbg_ = Exp_phi.transpose() * dR_dbg_ - Jr * dt;

  const Eigen::Vector3d acc = R_m * a;
  dp_ += dv_ * dt + 0.5 * acc * dt2;
  dv_ += acc * dt;
  dR_ = dR_ * Exp_phi;
  // Keeps Delta R a rotation over thousands of steps.
  const Eigen::Quaterniond q(dR_);
  dR_ = q.normalized().toRotationMatrix();
  dt_ += dt;
}

Eigen::Matrix3d ImuPreintegration::corrected_R(const Eigen::Vector3d& gyro_bias) const {
  return dR_ * so3::exp(dR_dbg_ * (gyro_bias - bg_));
}

Eigen::Vector3d ImuPreintegration::corrected_v(const Eigen::Vector3d& gyro_bias,
                                               const Eigen::Vector3d& accel_bias) const {
  return dv_ + dv_dbg_ * (gyro_bias - bg_) + dv_dba_ * (accel_bias - ba_);
}

Eigen::Vector3d ImuPreintegration::corrected_p(const Eigen::Vector3d& gyro_bias,
                                               const Eigen::Vector3d& accel_bias) const {
  return dp_ + dp_dbg_ * (gyro_bias - bg_) + dp_dba_ * (accel_bias - ba_);
}

PreintegrationResidual ImuPreintegration::residual(const NavState& i, const NavState& j,
                                                   const Eigen::Vector3d& g) const {
  PreintegrationResidual out;
  const Eigen::Vector3d dbg = i.bg - bg_;
  const Eigen::Matrix3d Rc = corrected_R(i.bg);
  const Eigen::Matrix3d E = Rc.transpose() * i.R.transpose() * j.R;
  const Eigen::Vector3d rR = so3::log(E);
  const Eigen::Vector3d vel = j.v - i.v - g * dt_;
  const Eigen::Vector3d pos = j.p - i.p - i.v * dt_ - 0.5 * g * dt_ * dt_;
  const Eigen::Matrix3d RiT = i.R.transpose();
  out.r.segment<3>(0) = rR;
  out.r.segment<3>(3) = RiT * vel - corrected_v(i.bg, i.ba);
  out.r.segment<3>(6) = RiT * pos - corrected_p(i.bg, i.ba);

  const Eigen::Matrix3d Jr_inv = so3::right_jacobian_inverse(rR);
  // State i: columns [phi, v, p, bg, ba].
  out.J_i.block<3, 3>(0, 0) = -Jr_inv * j.R.transpose() * i.R;
  out.J_i.block<3, 3>(0, 9) =
      -Jr_inv * E.transpose() * so3::right_jacobian(dR_dbg_ * dbg) * dR_dbg_;
  out.J_i.block<3, 3>(3, 0) = so3::hat(RiT * vel);
  out.J_i.block<3, 3>(3, 3) = -RiT;
  out.J_i.block<3, 3>(3, 9) = -dv_dbg_;
  out.J_i.block<3, 3>(3, 12) = -dv_dba_;
  out.J_i.block<3, 3>(6, 0) = so3::hat(RiT * pos);
  out.J_i.block<3, 3>(6, 3) = -RiT * dt_;
  out.J_i.block<3, 3>(6, 6) = -RiT;
  out.J_i.block<3, 3>(6, 9) = -dp_dbg_;
  out.J_i.block<3, 3>(6, 12) = -dp_dba_;
  // State j.
  out.J_j.block<3, 3>(0, 0) = Jr_inv;
  out.J_j.block<3, 3>(3, 3) = RiT;
  out.J_j.block<3, 3>(6, 6) = RiT;
  return out;
}

Eigen::Matrix<double, 6, 6> ImuPreintegration::bias_walk_covariance() const {
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  Q.block<3, 3>(0, 0).diagonal().setConstant(noise_.gyro_random_walk * noise_.gyro_random_walk *
                                             dt_);
  Q.block<3, 3>(3, 3).diagonal().setConstant(noise_.accel_random_walk * noise_.accel_random_walk *
                                             dt_);
  return Q;
}

}  // namespace aploop::vo
