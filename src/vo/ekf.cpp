#include "aploop/vo/ekf.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/vo/imu_integration.hpp"

namespace aploop::vo {

namespace idx = ekf_index;

namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

}  // namespace

std::string EkfOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("gyro_noise_density", gyro_noise_density)
      .non_negative("gyro_random_walk", gyro_random_walk)
      .non_negative("accel_noise_density", accel_noise_density)
      .non_negative("accel_random_walk", accel_random_walk)
      .non_negative("log_scale_random_walk", log_scale_random_walk)
      .fail_if(!gravity.allFinite(), "gravity must be finite")
      .positive("max_gyro", max_gyro)
      .positive("max_accel", max_accel)
      .positive("max_imu_gap", max_imu_gap)
      .non_negative("gap_gyro_noise_density", gap_gyro_noise_density)
      .non_negative("gap_accel_noise_density", gap_accel_noise_density)
      .positive("max_hold_step", max_hold_step)
      .positive("chi2_gate", chi2_gate)
      .non_negative("stamp_tolerance", stamp_tolerance)
      .non_negative("scale_min_snr", scale_min_snr);
  return v.message();
}

const char* to_string(VoStatus status) {
  switch (status) {
    case VoStatus::kAccepted:
      return "accepted";
    case VoStatus::kNotInitialised:
      return "not initialised";
    case VoStatus::kBadMeasurement:
      return "bad measurement";
    case VoStatus::kStale:
      return "stale";
    case VoStatus::kCloneMismatch:
      return "clone mismatch";
    case VoStatus::kGated:
      return "gated";
    case VoStatus::kNumerical:
      return "numerical";
  }
  return "?";
}

// ---------------------------------------------------------------------------
// Nominal state and models.

EkfState EkfState::plus(const EkfErrorVector& dx) const {
  EkfState out = *this;
  out.p += dx.segment<3>(idx::kP);
  out.v += dx.segment<3>(idx::kV);
  out.q = (q * so3::exp_quaternion(dx.segment<3>(idx::kTheta))).normalized();
  out.gyro_bias += dx.segment<3>(idx::kGyroBias);
  out.accel_bias += dx.segment<3>(idx::kAccelBias);
  out.log_scale += dx(idx::kLogScale);
  out.p_clone += dx.segment<3>(idx::kCloneP);
  out.q_clone = (q_clone * so3::exp_quaternion(dx.segment<3>(idx::kCloneTheta))).normalized();
  return out;
}

EkfErrorVector EkfState::minus(const EkfState& ref) const {
  EkfErrorVector dx;
  dx.segment<3>(idx::kP) = p - ref.p;
  dx.segment<3>(idx::kV) = v - ref.v;
  dx.segment<3>(idx::kTheta) = so3::log(ref.q.conjugate() * q);
  dx.segment<3>(idx::kGyroBias) = gyro_bias - ref.gyro_bias;
  dx.segment<3>(idx::kAccelBias) = accel_bias - ref.accel_bias;
  dx(idx::kLogScale) = log_scale - ref.log_scale;
  dx.segment<3>(idx::kCloneP) = p_clone - ref.p_clone;
  dx.segment<3>(idx::kCloneTheta) = so3::log(ref.q_clone.conjugate() * q_clone);
  return dx;
}

bool EkfState::all_finite() const {
  return p.allFinite() && v.allFinite() && q.coeffs().allFinite() && gyro_bias.allFinite() &&
         accel_bias.allFinite() && std::isfinite(log_scale) && p_clone.allFinite() &&
         q_clone.coeffs().allFinite();
}

EkfState propagate_nominal(const EkfState& x, const ImuSample& a, const ImuSample& b,
                           const Eigen::Vector3d& gravity, EkfTransition* F) {
  const double dt = b.t - a.t;
  const Eigen::Vector3d phi = (0.5 * (a.gyro + b.gyro) - x.gyro_bias) * dt;
  const Eigen::Quaterniond dq = so3::exp_quaternion(phi);
  EkfState out = x;
  out.q = (x.q * dq).normalized();
  const Matrix3 R0 = x.q.toRotationMatrix(), R1 = out.q.toRotationMatrix();
  const Eigen::Vector3d f0 = a.accel - x.accel_bias, f1 = b.accel - x.accel_bias;
  const Eigen::Vector3d acc = 0.5 * (R0 * f0 + R1 * f1) + gravity;
  out.p = x.p + x.v * dt + 0.5 * dt * dt * acc;
  out.v = x.v + acc * dt;
  if (F == nullptr) return out;

  // Jacobian of exactly this step (not of the continuous model), so the
  // covariance follows the discrete integrator to first order.
  // theta1 = dR^T theta0 - Jr(phi) dt dbg; the mean acceleration sees
  // theta0 through R0 and theta1 through R1.
  const Matrix3 dRt = dq.toRotationMatrix().transpose();
  const Matrix3 Jr_dt = so3::right_jacobian(phi) * dt;
  const Matrix3 R1f1 = R1 * so3::hat(f1);
  const Matrix3 dacc_dtheta = -0.5 * (R0 * so3::hat(f0) + R1f1 * dRt);
  const Matrix3 dacc_dbg = 0.5 * R1f1 * Jr_dt;
  const Matrix3 dacc_dba = -0.5 * (R0 + R1);
  const Matrix3 I = Matrix3::Identity();
  F->setIdentity();
  F->block<3, 3>(idx::kP, idx::kV) = dt * I;
  F->block<3, 3>(idx::kP, idx::kTheta) = 0.5 * dt * dt * dacc_dtheta;
  F->block<3, 3>(idx::kP, idx::kGyroBias) = 0.5 * dt * dt * dacc_dbg;
  F->block<3, 3>(idx::kP, idx::kAccelBias) = 0.5 * dt * dt * dacc_dba;
  F->block<3, 3>(idx::kV, idx::kTheta) = dt * dacc_dtheta;
  F->block<3, 3>(idx::kV, idx::kGyroBias) = dt * dacc_dbg;
  F->block<3, 3>(idx::kV, idx::kAccelBias) = dt * dacc_dba;
  F->block<3, 3>(idx::kTheta, idx::kTheta) = dRt;
  F->block<3, 3>(idx::kTheta, idx::kGyroBias) = -Jr_dt;
  return out;
}

VoPrediction predict_vo(const EkfState& x) {
  VoPrediction out;
  out.translation = std::exp(-x.log_scale) * (x.q_clone.conjugate() * (x.p - x.p_clone));
  out.rotation = (x.q_clone.conjugate() * x.q).normalized();
  return out;
}

Vector6 vo_residual(const EkfState& x, const VoMotion& z) {
  const VoPrediction pred = predict_vo(x);
  Vector6 r;
  r.head<3>() = z.translation - pred.translation;
  r.tail<3>() = so3::log(pred.rotation.conjugate() * z.rotation);
  return r;
}

EkfVoJacobian vo_jacobian(const EkfState& x) {
  // h_t = Exp(-dtheta_c) R_c^T (p - p_c) exp(-log lambda),
  // h_R = R_c^T R ~= dR Exp(dtheta - dR^T dtheta_c).
  const Matrix3 Rct = x.q_clone.conjugate().toRotationMatrix();
  const double s = std::exp(-x.log_scale);
  const Eigen::Vector3d d = Rct * (x.p - x.p_clone);
  const Matrix3 dRt = (x.q_clone.conjugate() * x.q).toRotationMatrix().transpose();
  EkfVoJacobian H = EkfVoJacobian::Zero();
  H.block<3, 3>(0, idx::kP) = s * Rct;
  H.block<3, 3>(0, idx::kCloneP) = -s * Rct;
  H.block<3, 3>(0, idx::kCloneTheta) = s * so3::hat(d);
  H.block<3, 1>(0, idx::kLogScale) = -s * d;
  H.block<3, 3>(3, idx::kTheta) = Matrix3::Identity();
  H.block<3, 3>(3, idx::kCloneTheta) = -dRt;
  return H;
}

// ---------------------------------------------------------------------------
// Filter.

Ekf::Ekf(const EkfOptions& options) : options_(options) { require_valid(options_.validate()); }

void Ekf::initialise(double t, const Eigen::Quaterniond& q_world_body, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& v, double lambda, const EkfInitialSigmas& sigmas,
                     const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) {
  require(std::isfinite(t), "ekf.initialise: t must be finite");
  require(q_world_body.coeffs().allFinite() && q_world_body.norm() > 0.5,
          "ekf.initialise: q_world_body must be a finite unit quaternion");
  require(p.allFinite() && v.allFinite(), "ekf.initialise: p and v must be finite");
  require(gyro_bias.allFinite() && accel_bias.allFinite(), "ekf.initialise: biases must be finite");
  require(std::isfinite(lambda) && lambda > 0.0, "ekf.initialise: lambda must be > 0");
  const double sig[] = {sigmas.position,  sigmas.velocity,   sigmas.roll_pitch, sigmas.yaw,
                        sigmas.gyro_bias, sigmas.accel_bias, sigmas.log_scale};
  const char* names[] = {"position",  "velocity",   "roll_pitch", "yaw",
                         "gyro_bias", "accel_bias", "log_scale"};
  for (int i = 0; i < 7; ++i) {
    require(std::isfinite(sig[i]) && sig[i] >= 0.0,
            std::string("ekf.initialise: sigmas.") + names[i] + " must be finite and >= 0");
  }
  x_ = EkfState{};
  x_.q = q_world_body.normalized();
  x_.p = p;
  x_.v = v;
  x_.gyro_bias = gyro_bias;
  x_.accel_bias = accel_bias;
  x_.log_scale = std::log(lambda);
  P_.setZero();
  const Matrix3 I = Matrix3::Identity();
  P_.block<3, 3>(idx::kP, idx::kP) = sigmas.position * sigmas.position * I;
  P_.block<3, 3>(idx::kV, idx::kV) = sigmas.velocity * sigmas.velocity * I;
  // Roll/pitch and yaw are about world axes; the error is in the body.
  const Matrix3 R = x_.q.toRotationMatrix();
  const Eigen::Vector3d world_var(sigmas.roll_pitch * sigmas.roll_pitch,
                                  sigmas.roll_pitch * sigmas.roll_pitch, sigmas.yaw * sigmas.yaw);
  P_.block<3, 3>(idx::kTheta, idx::kTheta) = R.transpose() * world_var.asDiagonal() * R;
  P_.block<3, 3>(idx::kGyroBias, idx::kGyroBias) = sigmas.gyro_bias * sigmas.gyro_bias * I;
  P_.block<3, 3>(idx::kAccelBias, idx::kAccelBias) = sigmas.accel_bias * sigmas.accel_bias * I;
  P_(idx::kLogScale, idx::kLogScale) = sigmas.log_scale * sigmas.log_scale;
  time_ = t;
  if (!have_last_) last_good_t_ = t;
  in_gap_ = false;
  initialised_ = true;
  reclone();
}

ImuSample Ekf::at_rest() const {
  ImuSample s;
  s.t = time_;
  s.gyro = x_.gyro_bias;
  s.accel = x_.q.conjugate() * (-options_.gravity) + x_.accel_bias;
  return s;
}

bool Ekf::step(const ImuSample& a, const ImuSample& b, bool gap) {
  const double dt = b.t - a.t;
  if (!(dt > 0.0)) return true;
  EkfTransition F;
  const EkfState x1 = propagate_nominal(x_, a, b, options_.gravity, &F);
  // Discretised continuous white noise: an accelerometer noise of density
  // s gives dt s^2 on v, dt^3 s^2 / 3 on p and dt^2 s^2 / 2 between them;
  // the gyro noise dt s^2 on theta; the random walks dt s^2 on their states.
  const double sg = gap ? std::max(options_.gyro_noise_density, options_.gap_gyro_noise_density)
                        : options_.gyro_noise_density;
  const double sa = gap ? std::max(options_.accel_noise_density, options_.gap_accel_noise_density)
                        : options_.accel_noise_density;
  const double qa = sa * sa * dt;
  const Matrix3 I = Matrix3::Identity();
  EkfTransition Pss = F * P_.topLeftCorner<kEkfCoreDim, kEkfCoreDim>() * F.transpose();
  Pss.block<3, 3>(idx::kP, idx::kP) += qa * dt * dt / 3.0 * I;
  Pss.block<3, 3>(idx::kP, idx::kV) += qa * dt / 2.0 * I;
  Pss.block<3, 3>(idx::kV, idx::kP) += qa * dt / 2.0 * I;
  Pss.block<3, 3>(idx::kV, idx::kV) += qa * I;
  Pss.block<3, 3>(idx::kTheta, idx::kTheta) += sg * sg * dt * I;
  Pss.block<3, 3>(idx::kGyroBias, idx::kGyroBias) +=
      options_.gyro_random_walk * options_.gyro_random_walk * dt * I;
  Pss.block<3, 3>(idx::kAccelBias, idx::kAccelBias) +=
      options_.accel_random_walk * options_.accel_random_walk * dt * I;
  Pss(idx::kLogScale, idx::kLogScale) +=
      options_.log_scale_random_walk * options_.log_scale_random_walk * dt;
  const Eigen::Matrix<double, kEkfCoreDim, 6> Psc =
      F * P_.topRightCorner<kEkfCoreDim, kEkfErrorDim - kEkfCoreDim>();
  if (!x1.all_finite() || !Pss.allFinite() || !Psc.allFinite()) return false;
  x_ = x1;
  P_.topLeftCorner<kEkfCoreDim, kEkfCoreDim>() = 0.5 * (Pss + Pss.transpose());
  P_.topRightCorner<kEkfCoreDim, 6>() = Psc;
  P_.bottomLeftCorner<6, kEkfCoreDim>() = Psc.transpose();
  time_ = b.t;
  return true;
}

bool Ekf::hold(const ImuSample& held, double t, bool gap) {
  const double t0 = time_;
  const int n = std::max(1, static_cast<int>(std::ceil((t - t0) / options_.max_hold_step)));
  ImuSample a = held, b = held;
  for (int i = 1; i <= n; ++i) {
    a.t = time_;
    b.t = i == n ? t : t0 + (t - t0) * i / n;
    if (!step(a, b, gap)) return false;
  }
  return true;
}

ImuStatus Ekf::propagate(const ImuSample& s) {
  if (!s.finite()) {
    ++counters_.imu_non_finite;
    return ImuStatus::kNonFinite;
  }
  if (s.gyro.norm() > options_.max_gyro || s.accel.norm() > options_.max_accel) {
    ++counters_.imu_outliers;
    return ImuStatus::kOutlier;
  }
  if (!initialised_) {
    // Kept so the first steps after initialise have a sample to start from.
    if (have_last_ && s.t < last_.t) {
      ++counters_.imu_out_of_order;
      return ImuStatus::kOutOfOrder;
    }
    last_ = s;
    have_last_ = true;
    last_good_t_ = s.t;
    return ImuStatus::kNotInitialised;
  }
  if (s.t < time_) {
    ++counters_.imu_out_of_order;
    return ImuStatus::kOutOfOrder;
  }
  const double dt = s.t - time_;
  bool ok = true;
  if (s.t - last_good_t_ > options_.max_imu_gap) {
    // Interpolating across a long gap would invent a motion; holding the
    // last good sample with inflated noise lets the covariance say so. The
    // age counts from the last sample, not from time_, as frame stamps may
    // have been reached inside the gap by propagate_to.
    if (!in_gap_) ++counters_.imu_gaps;
    ok = hold(have_last_ ? last_ : at_rest(), s.t, true);
  } else if (dt > 0.0) {
    ImuSample a = have_last_ ? last_ : s;
    a.t = time_;
    ok = step(a, s, false);
  }
  if (!ok) {
    ++counters_.imu_numerical;
    return ImuStatus::kNumerical;
  }
  last_ = s;
  have_last_ = true;
  last_good_t_ = s.t;
  in_gap_ = false;
  ++counters_.imu_accepted;
  return ImuStatus::kAccepted;
}

bool Ekf::propagate_to(double t) {
  if (!initialised_ || !std::isfinite(t) || t < time_ - options_.stamp_tolerance) return false;
  if (t <= time_) return true;
  const bool gap = t - last_good_t_ > options_.max_imu_gap;
  if (gap && !in_gap_) {
    ++counters_.imu_gaps;
    in_gap_ = true;
  }
  if (!hold(have_last_ ? last_ : at_rest(), t, gap)) {
    ++counters_.imu_numerical;
    return false;
  }
  return true;
}

void Ekf::reclone() {
  if (!initialised_) return;
  x_.p_clone = x_.p;
  x_.q_clone = x_.q;
  // The clone's error is the current pose error: copy its rows and columns
  // (P := J P J^T with J replacing the clone rows by the pose rows).
  P_.block<3, kEkfErrorDim>(idx::kCloneP, 0) = P_.block<3, kEkfErrorDim>(idx::kP, 0);
  P_.block<3, kEkfErrorDim>(idx::kCloneTheta, 0) = P_.block<3, kEkfErrorDim>(idx::kTheta, 0);
  P_.block<kEkfErrorDim, 3>(0, idx::kCloneP) = P_.block<kEkfErrorDim, 3>(0, idx::kP);
  P_.block<kEkfErrorDim, 3>(0, idx::kCloneTheta) = P_.block<kEkfErrorDim, 3>(0, idx::kTheta);
  clone_time_ = time_;
}

void Ekf::reset_scale(double lambda, double sigma_log_scale) {
  require(std::isfinite(lambda) && lambda > 0.0, "ekf.reset_scale: lambda must be > 0");
  require(std::isfinite(sigma_log_scale) && sigma_log_scale >= 0.0,
          "ekf.reset_scale: sigma_log_scale must be finite and >= 0");
  x_.log_scale = std::log(lambda);
  P_.row(idx::kLogScale).setZero();
  P_.col(idx::kLogScale).setZero();
  P_(idx::kLogScale, idx::kLogScale) = sigma_log_scale * sigma_log_scale;
}

VoUpdateResult Ekf::update(const VoMotion& z) {
  VoUpdateResult res;
  if (!initialised_) {
    ++counters_.vo_rejected_other;
    return res;
  }
  if (!std::isfinite(z.t) || z.t < time_ - options_.stamp_tolerance) {
    ++counters_.vo_rejected_other;
    res.reason = std::isfinite(z.t) ? VoStatus::kStale : VoStatus::kBadMeasurement;
    return res;
  }
  if (z.t > time_ + options_.stamp_tolerance && !propagate_to(z.t)) {
    ++counters_.vo_rejected_other;
    res.reason = VoStatus::kNumerical;
    return res;
  }
  // From here the filter is at the frame: whatever happens, the next VO
  // motion starts here, so the clone moves.
  auto reject = [&](VoStatus why) {
    if (why == VoStatus::kGated) {
      ++counters_.vo_gated;
      ++counters_.vo_consecutive_gated;
    } else {
      ++counters_.vo_rejected_other;
    }
    res.accepted = false;
    res.reason = why;
    reclone();
    return res;
  };
  if (!std::isfinite(z.t_prev) || std::abs(z.t_prev - clone_time_) > options_.stamp_tolerance)
    return reject(VoStatus::kCloneMismatch);
  if (!(z.t > z.t_prev) || !z.translation.allFinite() || !z.rotation.coeffs().allFinite() ||
      std::abs(z.rotation.norm() - 1.0) > 1e-3 || !z.covariance.allFinite())
    return reject(VoStatus::kBadMeasurement);
  const Matrix6 Rn = 0.5 * (z.covariance + z.covariance.transpose());
  if (Eigen::LLT<Matrix6>(Rn).info() != Eigen::Success) return reject(VoStatus::kBadMeasurement);

  // A VO translation within its noise says next to nothing about lambda,
  // while linearising d / lambda there with lambda still uncertain lets the
  // update explain noise by moving lambda (and v along with it). The scale
  // column is used only when both the measured and the predicted motion
  // (the linearisation point, -h being the column) are significant.
  const Eigen::LLT<Eigen::Matrix3d> Rtt(Rn.topLeftCorner<3, 3>());
  const Eigen::Vector3d h = predict_vo(x_).translation;
  const double min_chi2 = options_.scale_min_snr * options_.scale_min_snr;
  const bool scale_observed =
      z.translation.dot(Rtt.solve(z.translation)) >= min_chi2 && h.dot(Rtt.solve(h)) >= min_chi2;
  const Vector6 r = vo_residual(x_, z);
  EkfVoJacobian H = vo_jacobian(x_);
  if (!scale_observed) H.col(idx::kLogScale).setZero();
  const Eigen::Matrix<double, kEkfErrorDim, 6> PHt = P_ * H.transpose();
  const Matrix6 S = H * PHt + Rn;
  const Eigen::LLT<Matrix6> llt(S);
  if (llt.info() != Eigen::Success || !r.allFinite()) return reject(VoStatus::kNumerical);
  res.chi2 = r.dot(llt.solve(r));
  if (!std::isfinite(res.chi2)) return reject(VoStatus::kNumerical);
  if (res.chi2 > options_.chi2_gate) return reject(VoStatus::kGated);

  const Eigen::Matrix<double, kEkfErrorDim, 6> K = llt.solve(PHt.transpose()).transpose();
  const EkfErrorVector dx = K * r;
  // Joseph form: stays symmetric positive semi-definite with a suboptimal
  // or badly rounded gain, unlike (I - KH) P.
  EkfCovariance IKH = EkfCovariance::Identity() - K * H;
  EkfCovariance Pn = IKH * P_ * IKH.transpose() + K * Rn * K.transpose();
  // Reset of the rotation errors to the corrected attitudes (Sola 2017,
  // eq. 287): dtheta_new ~= (I - [dtheta_hat/2]x) dtheta.
  EkfCovariance G = EkfCovariance::Identity();
  G.block<3, 3>(idx::kTheta, idx::kTheta) -= so3::hat(0.5 * dx.segment<3>(idx::kTheta));
  G.block<3, 3>(idx::kCloneTheta, idx::kCloneTheta) -=
      so3::hat(0.5 * dx.segment<3>(idx::kCloneTheta));
  Pn = G * Pn * G.transpose();
  const EkfState xn = x_.plus(dx);
  if (!xn.all_finite() || !Pn.allFinite()) return reject(VoStatus::kNumerical);
  x_ = xn;
  P_ = 0.5 * (Pn + Pn.transpose());
  ++counters_.vo_accepted;
  counters_.vo_consecutive_gated = 0;
  res.accepted = true;
  res.reason = VoStatus::kAccepted;
  reclone();
  return res;
}

Eigen::Isometry3d Ekf::pose() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = x_.q.toRotationMatrix();
  T.translation() = x_.p;
  return T;
}

double Ekf::scale() const { return std::exp(x_.log_scale); }

double Ekf::log_scale_sigma() const {
  return std::sqrt(std::max(0.0, P_(idx::kLogScale, idx::kLogScale)));
}

}  // namespace aploop::vo
