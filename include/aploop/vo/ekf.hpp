#pragma once
// Error-state EKF fusing the IMU (gyro and accelerometer, with bias states)
// and the VO's relative motion into a metric pose and velocity (issue 4,
// step 8).
//
// Nominal state: position p and velocity v in the world (z up), attitude
// q = R_world_body, gyro bias b_g, accelerometer bias b_a, log lambda (the
// VO translation times lambda is metric; the log keeps lambda positive and
// makes its error relative), and a stochastic clone (p_c, q_c) of the pose
// at the last VO frame (Roumeliotis & Burdick, ICRA 2002), so a relative VO
// motion is a measurement of the current state against the clone with the
// correlations between both kept.
//
// Error state (22): [dp, dv, dtheta, db_g, db_a, dlog_lambda | dp_c,
// dtheta_c], rotations perturbed on the right (R = R_hat Exp(dtheta)) as
// the VoMotion covariance is. Propagation integrates the nominal state with
// the midpoint rule between consecutive samples and propagates the
// covariance with the exact Jacobian of that discrete step.
//
// Use per camera frame: propagate() every IMU sample up to the frame stamp,
// propagate_to(stamp), then update() with the VO motion from the previous
// frame (or reclone() when the VO has none). After a VO re-initialisation
// (new arbitrary scale), reset_scale() before the first new motion.
//
// Known limits: a plain (not observability-constrained) EKF, so like every
// such VIO filter it is somewhat overconfident in the unobservable
// directions (yaw, position) and, after a large initial scale error, in
// lambda; what the scale transient leaves in the position stays. Lambda is
// learnt only from VO translations well above their noise (scale_min_snr).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aploop/vo/imu_sample.hpp"
#include "aploop/vo/vo_motion.hpp"

namespace aploop::vo {

inline constexpr int kEkfCoreDim = 16;   ///< p, v, theta, b_g, b_a, log lambda
inline constexpr int kEkfErrorDim = 22;  ///< core + clone (p_c, theta_c)
/// Offsets of the blocks in the error state.
namespace ekf_index {
inline constexpr int kP = 0, kV = 3, kTheta = 6, kGyroBias = 9, kAccelBias = 12, kLogScale = 15,
                     kCloneP = 16, kCloneTheta = 19;
}

using EkfErrorVector = Eigen::Matrix<double, kEkfErrorDim, 1>;
using EkfCovariance = Eigen::Matrix<double, kEkfErrorDim, kEkfErrorDim>;
using EkfTransition = Eigen::Matrix<double, kEkfCoreDim, kEkfCoreDim>;
using EkfVoJacobian = Eigen::Matrix<double, 6, kEkfErrorDim>;

struct EkfOptions {
  // Continuous-time IMU noise (Kalibr / EuRoC sensor.yaml model); defaults
  // are those of the simulated MPU-6050 class sensor (sim/imu.hpp).
  double gyro_noise_density = 8.73e-5;   ///< [rad/s/sqrt(Hz)]
  double gyro_random_walk = 2.0e-5;      ///< [rad/s^2/sqrt(Hz)]
  double accel_noise_density = 3.92e-3;  ///< [m/s^2/sqrt(Hz)]
  double accel_random_walk = 6.0e-4;     ///< [m/s^3/sqrt(Hz)]
  /// Random walk of log lambda: the VO scale drifts slowly [1/sqrt(s)].
  double log_scale_random_walk = 2.0e-3;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< World frame [m/s^2].
  /// Samples with |gyro| or |accel| above these are outliers (the MPU-6050's
  /// largest ranges are 2000 deg/s and 16 g).
  double max_gyro = 35.0;          ///< [rad/s]
  double max_accel = 16.0 * 9.81;  ///< [m/s^2]
  /// A sample older than this when the next arrives (or a frame stamp is
  /// reached) makes a gap, bridged by holding it [s].
  double max_imu_gap = 0.05;
  /// Noise densities while a sample is held across a gap. A held sample
  /// misses the flight's changes of rate and acceleration, an error far
  /// above the sensor noise (a quadcopter changes its rate by ~0.5 rad/s and
  /// its acceleration by ~1 m/s^2 within 0.5 s), so these are absolute
  /// values, not factors on the sensor's densities; the larger of the two
  /// densities is used.
  double gap_gyro_noise_density = 0.1;   ///< [rad/s/sqrt(Hz)]
  double gap_accel_noise_density = 1.0;  ///< [m/s^2/sqrt(Hz)]
  double max_hold_step = 0.005;          ///< Step while holding a sample [s].
  /// Mahalanobis gate on the 6-dof VO residual: chi^2(6) 99.9 % quantile.
  double chi2_gate = 22.458;
  double stamp_tolerance = 1e-4;
  /// lambda is updated only from VO translations of at least this many
  /// sigmas (Mahalanobis): below, the translation is mostly noise.
  double scale_min_snr = 3.0;  ///< Stamps closer than this are equal [s].

  /// "" when valid, else "<owner>.<field> = <value>: must be <constraint>".
  [[nodiscard]] std::string validate(std::string_view owner = "ekf") const;
};

/// Initial standard deviations of the error state.
struct EkfInitialSigmas {
  double position = 0.01;    ///< [m]
  double velocity = 0.05;    ///< [m/s]
  double roll_pitch = 0.02;  ///< [rad], about the world x and y axes
  double yaw = 0.02;         ///< [rad], about the world z axis
  double gyro_bias = 0.01;   ///< [rad/s]
  double accel_bias = 0.1;   ///< [m/s^2]
  double log_scale = 1.0;    ///< Of log lambda (1.0: lambda known within ~e).
};

/// The nominal state.
struct EkfState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< R_world_body
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  double log_scale = 0.0;  ///< log lambda; metric = lambda * VO
  Eigen::Vector3d p_clone = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_clone = Eigen::Quaterniond::Identity();

  /// x [+] dx: vectors add, rotations compose on the right.
  [[nodiscard]] EkfState plus(const EkfErrorVector& dx) const;
  /// this [-] ref, the inverse of plus: ref.plus(this->minus(ref)) == this.
  [[nodiscard]] EkfErrorVector minus(const EkfState& ref) const;
  [[nodiscard]] bool all_finite() const;
};

// The nominal models, public so that tests can check the Jacobians against
// finite differences of exactly the functions the filter runs.

/// One midpoint step from sample a to sample b (dt = b.t - a.t): the
/// attitude turns by the mean bias-free rate, the world acceleration is the
/// mean of both rotated specific forces plus gravity. With `F`, also the
/// Jacobian of the step in the core error state.
EkfState propagate_nominal(const EkfState& x, const ImuSample& a, const ImuSample& b,
                           const Eigen::Vector3d& gravity, EkfTransition* F = nullptr);

/// The VO motion predicted by x: R_c^T (p - p_c) / lambda and R_c^T R.
struct VoPrediction {
  Eigen::Vector3d translation;
  Eigen::Quaterniond rotation;
};
VoPrediction predict_vo(const EkfState& x);
/// [translation residual; Log(predicted^T measured)].
Eigen::Matrix<double, 6, 1> vo_residual(const EkfState& x, const VoMotion& z);
/// d residual-model / d error state (the H of the update).
EkfVoJacobian vo_jacobian(const EkfState& x);

enum class ImuStatus {
  kAccepted,
  kNotInitialised,  ///< Remembered as the last sample, no propagation.
  kNonFinite,       ///< Rejected: a NaN or infinity.
  kOutlier,         ///< Rejected: above max_gyro or max_accel.
  kOutOfOrder,      ///< Dropped: older than the filter.
  kNumerical,       ///< Refused: the step would make the state non-finite.
};

enum class VoStatus {
  kAccepted,
  kNotInitialised,
  kBadMeasurement,  ///< Non-finite values, t <= t_prev, covariance not SPD.
  kStale,           ///< Measurement older than the filter.
  kCloneMismatch,   ///< t_prev is not the clone's stamp.
  kGated,           ///< Mahalanobis distance above chi2_gate.
  kNumerical,       ///< The update would make the state non-finite.
};
const char* to_string(VoStatus status);

struct VoUpdateResult {
  bool accepted = false;
  double chi2 = 0.0;  ///< Squared Mahalanobis distance (0 when not computed).
  VoStatus reason = VoStatus::kNotInitialised;
};

struct EkfCounters {
  long imu_accepted = 0;
  long imu_non_finite = 0;
  long imu_outliers = 0;
  long imu_out_of_order = 0;
  long imu_numerical = 0;
  long imu_gaps = 0;  ///< Gaps longer than max_imu_gap bridged by holding.
  long vo_accepted = 0;
  long vo_gated = 0;
  long vo_rejected_other = 0;  ///< Bad, stale, mismatched or numerical.
  /// Gated in a row since the last accepted update: a filter that gates
  /// every VO motion has diverged, and only the pipeline can re-initialise.
  long vo_consecutive_gated = 0;
  [[nodiscard]] long imu_rejected() const {
    return imu_non_finite + imu_outliers + imu_out_of_order + imu_numerical;
  }
  [[nodiscard]] long vo_rejected() const { return vo_gated + vo_rejected_other; }
};

class Ekf {
 public:
  /// Throws Error for invalid options.
  explicit Ekf(const EkfOptions& options = {});

  /// Starts the filter at time t; the clone is set to this pose. Throws
  /// Error for a non-finite input, lambda <= 0 or a negative sigma.
  void initialise(double t, const Eigen::Quaterniond& q_world_body, const Eigen::Vector3d& p,
                  const Eigen::Vector3d& v, double lambda, const EkfInitialSigmas& sigmas = {},
                  const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero(),
                  const Eigen::Vector3d& accel_bias = Eigen::Vector3d::Zero());
  [[nodiscard]] bool initialised() const { return initialised_; }

  /// Propagates to the sample's stamp. Invalid samples are rejected and
  /// counted, never used; a step longer than max_imu_gap holds the last good
  /// sample with the gap noise densities. Allocation-free.
  ImuStatus propagate(const ImuSample& sample);
  /// Propagates to exactly t by holding the last good sample (used to reach
  /// a frame stamp between two IMU samples). False if t is in the past or
  /// the filter is not initialised.
  bool propagate_to(double t);

  /// Fuses the VO motion from the clone (stamp t_prev) to now (stamp t;
  /// the filter is propagated there first if behind). Accepted or not, once
  /// the filter is at t the clone moves to the current pose (the next VO
  /// motion starts at this frame); only kNotInitialised, kStale and a failed
  /// propagation leave the clone where it was.
  VoUpdateResult update(const VoMotion& motion);
  /// Moves the clone to the current pose without an update (a frame without
  /// a VO motion).
  void reclone();
  /// Restarts the scale (the VO re-initialised with a new arbitrary scale):
  /// log lambda := log(lambda) with sigma `sigma_log_scale`, uncorrelated.
  void reset_scale(double lambda, double sigma_log_scale);

  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] double clone_time() const { return clone_time_; }
  [[nodiscard]] const EkfState& state() const { return x_; }
  [[nodiscard]] Eigen::Isometry3d pose() const;  ///< T_world_body
  [[nodiscard]] const Eigen::Vector3d& position() const { return x_.p; }
  [[nodiscard]] const Eigen::Vector3d& velocity() const { return x_.v; }
  [[nodiscard]] const Eigen::Quaterniond& orientation() const { return x_.q; }
  [[nodiscard]] const Eigen::Vector3d& gyro_bias() const { return x_.gyro_bias; }
  [[nodiscard]] const Eigen::Vector3d& accel_bias() const { return x_.accel_bias; }
  [[nodiscard]] double scale() const;  ///< lambda
  [[nodiscard]] const EkfCovariance& covariance() const { return P_; }
  /// 3x3 block at offset `index` (ekf_index::kP, kV, kTheta, ...).
  [[nodiscard]] Eigen::Matrix3d covariance3(int index) const {
    return P_.block<3, 3>(index, index);
  }
  [[nodiscard]] double log_scale_sigma() const;
  [[nodiscard]] const EkfCounters& counters() const { return counters_; }
  [[nodiscard]] const EkfOptions& options() const { return options_; }

 private:
  // One midpoint step a -> b; `gap` selects the gap noise densities.
  bool step(const ImuSample& a, const ImuSample& b, bool gap);
  // Holds `held` from time_ to t in steps of at most max_hold_step.
  bool hold(const ImuSample& held, double t, bool gap);
  // The sample to hold when none was received: at rest.
  [[nodiscard]] ImuSample at_rest() const;

  EkfOptions options_;
  bool initialised_ = false;
  double time_ = 0.0, clone_time_ = 0.0;
  EkfState x_;
  EkfCovariance P_ = EkfCovariance::Zero();
  bool have_last_ = false;
  ImuSample last_;            ///< Last good sample (its values; its stamp may be < time_).
  double last_good_t_ = 0.0;  ///< Stamp of the last good sample (or of initialise).
  bool in_gap_ = false;       ///< The current gap is already counted.
  EkfCounters counters_;
};

}  // namespace aploop::vo
