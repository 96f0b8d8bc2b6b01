// The EKF against known answers: its Jacobians against finite differences
// of the nominal models, the noise-free IMU against the simulated flight,
// and the fused filter against ground truth with a known VO scale.
#include "aploop/vo/ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "aploop/vo/imu_integration.hpp"

namespace aploop::vo {
namespace {

namespace idx = ekf_index;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

Eigen::Vector3d random_vector(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return {n(rng), n(rng), n(rng)};
}

EkfState random_state(std::mt19937& rng) {
  EkfState x;
  x.p = random_vector(rng, 2.0);
  x.v = random_vector(rng, 1.5);
  x.q = so3::exp_quaternion(random_vector(rng, 1.0));
  x.gyro_bias = random_vector(rng, 0.05);
  x.accel_bias = random_vector(rng, 0.3);
  x.log_scale = -0.8;
  x.p_clone = x.p - random_vector(rng, 0.3);
  x.q_clone = x.q * so3::exp_quaternion(random_vector(rng, 0.2));
  return x;
}

// ---------------------------------------------------------------------------
// Jacobians.

TEST(EkfJacobian, PlusAndMinusAreInverse) {
  std::mt19937 rng(1);
  const EkfState x = random_state(rng);
  EkfErrorVector dx;
  for (int i = 0; i < kEkfErrorDim; ++i) dx(i) = std::normal_distribution<double>(0, 0.3)(rng);
  EXPECT_LT((x.plus(dx).minus(x) - dx).norm(), 1e-12);
}

TEST(EkfJacobian, TransitionMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  const Eigen::Vector3d g(0, 0, -9.81);
  for (double dt : {0.005, 0.05}) {
    for (int trial = 0; trial < 5; ++trial) {
      const EkfState x = random_state(rng);
      ImuSample a{1.0, random_vector(rng, 1.5), random_vector(rng, 3.0) + Eigen::Vector3d(0, 0, 9)};
      ImuSample b{1.0 + dt, a.gyro + random_vector(rng, 0.3), a.accel + random_vector(rng, 0.5)};
      EkfTransition F;
      const EkfState x1 = propagate_nominal(x, a, b, g, &F);
      // The clone is not touched by propagation.
      EXPECT_EQ(x1.p_clone, x.p_clone);
      EXPECT_EQ(x1.q_clone.coeffs(), x.q_clone.coeffs());
      const double h = 1e-6;
      EkfTransition Fd;
      for (int j = 0; j < kEkfCoreDim; ++j) {
        const EkfErrorVector e = h * EkfErrorVector::Unit(j);
        const EkfErrorVector up = propagate_nominal(x.plus(e), a, b, g).minus(x1);
        const EkfErrorVector dn = propagate_nominal(x.plus(-e), a, b, g).minus(x1);
        Fd.col(j) = ((up - dn) / (2 * h)).head<kEkfCoreDim>();
      }
      const double err = (F - Fd).cwiseAbs().maxCoeff();
      EXPECT_LT(err, 1e-7) << "dt " << dt << "\nF\n" << F << "\nFD\n" << Fd;
      // A wrong block would be far above the tolerance: the theta-theta
      // block differs from identity by ~ |w| dt.
      EXPECT_GT((F.block<3, 3>(idx::kTheta, idx::kTheta) - Eigen::Matrix3d::Identity()).norm(),
                1e3 * 1e-7);
    }
  }
}

TEST(EkfJacobian, VoMeasurementMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const EkfState x = random_state(rng);
    const VoPrediction z0 = predict_vo(x);
    // A measurement equal to the prediction has zero residual.
    VoMotion z;
    z.translation = z0.translation;
    z.rotation = z0.rotation;
    EXPECT_LT(vo_residual(x, z).norm(), 1e-14);
    const EkfVoJacobian H = vo_jacobian(x);
    EkfVoJacobian Hd;
    const double h = 1e-6;
    auto model = [&](const EkfState& xs) {
      const VoPrediction p = predict_vo(xs);
      Vector6 m;
      m.head<3>() = p.translation - z0.translation;
      m.tail<3>() = so3::log(z0.rotation.conjugate() * p.rotation);
      return m;
    };
    for (int j = 0; j < kEkfErrorDim; ++j) {
      const EkfErrorVector e = h * EkfErrorVector::Unit(j);
      Hd.col(j) = (model(x.plus(e)) - model(x.plus(-e))) / (2 * h);
    }
    EXPECT_LT((H - Hd).cwiseAbs().maxCoeff(), 1e-8) << "H\n" << H << "\nFD\n" << Hd;
  }
}

// ---------------------------------------------------------------------------
// Simulated flights.

struct Flight {
  sim::FlightTrajectory traj;
  std::vector<sim::ImuSample> truth_imu;  // with the true biases
  std::vector<ImuSample> imu;
};

Flight make_flight(const std::string& scene, const sim::ImuNoise& noise, unsigned seed) {
  const auto spec = sim::make_scene(scene, sim::Preset::kFull, 4, false);
  Flight f{sim::FlightTrajectory(spec.design, spec.duration), {}, {}};
  f.truth_imu = sim::synthesize_imu(f.traj, 200.0, noise, seed);
  for (const auto& m : f.truth_imu) f.imu.push_back({m.t, m.gyro, m.accel});
  return f;
}

// Error of the estimate against the truth, in the filter's error convention.
Eigen::Matrix<double, 9, 1> pose_velocity_error(const Ekf& ekf, const sim::FlightState& s) {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = s.T_world_body.translation() - ekf.position();
  e.segment<3>(3) = s.velocity_world - ekf.velocity();
  e.segment<3>(6) =
      so3::log(ekf.orientation().conjugate() * Eigen::Quaterniond(s.T_world_body.linear()));
  return e;
}

TEST(EkfPropagation, IdealImuReproducesTheFlight) {
  const Flight f = make_flight("office", sim::ImuNoise::none(), 1);  // 38.4 s figure-of-eight
  for (bool frames : {false, true}) {
    Ekf ekf;
    const sim::FlightState s0 = f.traj.state(0);
    ekf.initialise(0.0, Eigen::Quaterniond(s0.T_world_body.linear()), s0.T_world_body.translation(),
                   s0.velocity_world, 1.0);
    double worst_p = 0, worst_r = 0, next_frame = 1.0 / 30 + 0.0013;
    for (const ImuSample& m : f.imu) {
      // Frames at 30 Hz off the 200 Hz grid, reached by propagate_to.
      if (frames && m.t > next_frame) {
        ASSERT_TRUE(ekf.propagate_to(next_frame));
        EXPECT_EQ(ekf.time(), next_frame);
        next_frame += 1.0 / 30;
      }
      ASSERT_EQ(ekf.propagate(m), ImuStatus::kAccepted);
      const auto e = pose_velocity_error(ekf, f.traj.state(ekf.time()));
      worst_p = std::max(worst_p, e.head<3>().norm());
      worst_r = std::max(worst_r, e.tail<3>().norm());
    }
    std::printf(
        "[ figures  ] ideal IMU, office 38.4 s%s: worst position %.4f m, attitude %.2e rad\n",
        frames ? " with 30 Hz propagate_to" : "", worst_p, worst_r);
    EXPECT_LT(worst_p, 0.05);
    EXPECT_LT(worst_r, 1e-3);
    EXPECT_EQ(ekf.counters().imu_rejected(), 0);
    EXPECT_EQ(ekf.counters().imu_gaps, 0);
    // The covariance stays symmetric positive semi-definite and grows.
    const EkfCovariance& P = ekf.covariance();
    EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<EkfCovariance>(P).eigenvalues().minCoeff(), -1e-12);
    EXPECT_GT(ekf.covariance3(idx::kP).trace(), 3 * 0.01 * 0.01);
  }
}

TEST(EkfPropagation, AtRestWithSettableGravityStaysPut) {
  // A tilted IMU at rest under a gravity of 9.80665: the filter with that
  // gravity stays put; with the default 9.81 it sinks by g_err t^2 / 2.
  const Eigen::Quaterniond q = so3::exp_quaternion(Eigen::Vector3d(0.2, -0.1, 0.5));
  const double g = 9.80665;
  auto run = [&](const EkfOptions& options) {
    Ekf ekf(options);
    ekf.initialise(0.0, q, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(), 1.0);
    for (int k = 0; k <= 2000; ++k) {
      ekf.propagate({0.005 * k, Eigen::Vector3d::Zero(), q.conjugate() * Eigen::Vector3d(0, 0, g)});
    }
    return Eigen::Vector3d(ekf.position() - Eigen::Vector3d(1, 2, 3));
  };
  EkfOptions options;
  options.gravity = Eigen::Vector3d(0, 0, -g);
  EXPECT_LT(run(options).norm(), 1e-9);
  EXPECT_NEAR(run(EkfOptions{}).z(), -0.5 * (9.81 - g) * 100.0, 1e-6);
}

// The VO measurement made from the ground truth: relative motion divided by
// the true scale, with noise drawn from its covariance.
class VoSource {
 public:
  VoSource(double lambda, unsigned seed) : lambda_(lambda), rng_(seed) {
    Vector6 sigma;
    sigma << 0.004, 0.004, 0.004, 0.002, 0.002, 0.002;  // VO units (1.5 mm at 0.37), rad
    Matrix6 corr = Matrix6::Identity();
    corr(0, 5) = corr(5, 0) = 0.4;  // a translation-rotation correlation
    corr(1, 3) = corr(3, 1) = -0.3;
    cov_ = sigma.asDiagonal() * corr * sigma.asDiagonal();
    L_ = cov_.llt().matrixL();
  }
  void set_lambda(double lambda) { lambda_ = lambda; }
  void set_noise_scale(double k) { L_ *= k; }
  VoMotion make(const sim::FlightTrajectory& traj, double t_prev, double t) {
    const sim::FlightState a = traj.state(t_prev), b = traj.state(t);
    Vector6 n;
    std::normal_distribution<double> n01;
    for (int i = 0; i < 6; ++i) n(i) = n01(rng_);
    n = L_ * n;
    VoMotion z;
    z.t_prev = t_prev;
    z.t = t;
    const Eigen::Matrix3d Ra = a.T_world_body.linear();
    z.translation =
        Ra.transpose() * (b.T_world_body.translation() - a.T_world_body.translation()) / lambda_ +
        n.head<3>();
    z.rotation = Eigen::Quaterniond(Ra.transpose() * b.T_world_body.linear()) *
                 so3::exp_quaternion(n.tail<3>());
    z.covariance = cov_;
    return z;
  }

 private:
  double lambda_;
  std::mt19937 rng_;
  Matrix6 cov_, L_;
};

struct RunConfig {
  std::string scene = "office";
  unsigned seed = 7;
  double lambda_true = 0.37, lambda_init = 0.74;
  double gap_start = -1, gap_end = -1;  // IMU samples dropped in [start, end)
  double reset_at = -1, lambda_after_reset = 1.3;
  bool ideal = false;  // noise-free IMU and VO
};

struct RunResult {
  double position_rmse = 0, worst_position = 0, lambda_rel_error = 0;
  double gyro_bias_error0 = 0, gyro_bias_error = 0, accel_bias_error0 = 0, accel_bias_error = 0;
  double nees9 = 0, nees_scale = 0;  // means over the frames after 5 s
  double gap_velocity_sigma = 0;     // sqrt(trace P_vv) right at the gap's end
  bool always_finite = true;
  EkfCounters counters;
};

RunResult run_fused(const RunConfig& cfg) {
  const Flight f =
      make_flight(cfg.scene, cfg.ideal ? sim::ImuNoise::none() : sim::ImuNoise{}, cfg.seed);
  VoSource vo(cfg.lambda_true, cfg.seed + 100);
  if (cfg.ideal) vo.set_noise_scale(0.0);
  Ekf ekf;
  const sim::FlightState s0 = f.traj.state(0);
  ekf.initialise(0.0, Eigen::Quaterniond(s0.T_world_body.linear()), s0.T_world_body.translation(),
                 s0.velocity_world, cfg.lambda_init);
  RunResult r;
  const Eigen::Vector3d bg_true0 = f.truth_imu.front().gyro_bias;
  const Eigen::Vector3d ba_true0 = f.truth_imu.front().accel_bias;
  r.gyro_bias_error0 = bg_true0.norm();
  r.accel_bias_error0 = ba_true0.norm();
  std::size_t i = 0;
  double t_prev = 0, sum_p2 = 0, sum_nees = 0, sum_nees_s = 0, lambda_true = cfg.lambda_true;
  int frames = 0, nees_frames = 0;
  bool gap_recorded = false;
  for (double t = 0.0021 + 0.05; t <= f.traj.duration(); t += 0.05) {
    for (; i < f.imu.size() && f.imu[i].t <= t; ++i) {
      if (f.imu[i].t >= cfg.gap_start && f.imu[i].t < cfg.gap_end) continue;
      ekf.propagate(f.imu[i]);
      if (!gap_recorded && cfg.gap_end > 0 && f.imu[i].t >= cfg.gap_end) {
        r.gap_velocity_sigma = std::sqrt(ekf.covariance3(idx::kV).trace());
        gap_recorded = true;
      }
    }
    ekf.propagate_to(t);
    if (cfg.reset_at > 0 && t_prev < cfg.reset_at && t >= cfg.reset_at) {
      lambda_true = cfg.lambda_after_reset;  // the VO restarted with a new scale
      vo.set_lambda(lambda_true);
      ekf.reset_scale(1.0, 1.0);
      EXPECT_DOUBLE_EQ(ekf.scale(), 1.0);
      EXPECT_DOUBLE_EQ(ekf.log_scale_sigma(), 1.0);
      EXPECT_EQ(ekf.covariance().row(idx::kLogScale).cwiseAbs().sum(), 1.0);
    }
    ekf.update(vo.make(f.traj, t_prev, t));
    t_prev = t;
    const sim::FlightState s = f.traj.state(t);
    r.always_finite = r.always_finite && ekf.state().all_finite() && ekf.covariance().allFinite();
    const auto e = pose_velocity_error(ekf, s);
    sum_p2 += e.head<3>().squaredNorm();
    r.worst_position = std::max(r.worst_position, e.head<3>().norm());
    ++frames;
    if (t > 5.0) {
      const Eigen::Matrix<double, 9, 9> P9 = ekf.covariance().topLeftCorner<9, 9>();
      sum_nees += e.dot(P9.ldlt().solve(e));
      const double el = std::log(lambda_true) - ekf.state().log_scale;
      sum_nees_s += el * el / ekf.covariance()(idx::kLogScale, idx::kLogScale);
      ++nees_frames;
    }
  }
  r.position_rmse = std::sqrt(sum_p2 / frames);
  r.lambda_rel_error = ekf.scale() / lambda_true - 1.0;
  r.gyro_bias_error = (ekf.gyro_bias() - f.truth_imu.back().gyro_bias).norm();
  r.accel_bias_error = (ekf.accel_bias() - f.truth_imu.back().accel_bias).norm();
  r.nees9 = sum_nees / nees_frames;
  r.nees_scale = sum_nees_s / nees_frames;
  r.counters = ekf.counters();
  return r;
}

void print(const char* what, const RunResult& r) {
  std::printf(
      "[ figures  ] %s: lambda error %+.2f %%, position RMSE %.3f m (worst %.3f m), |b_g| error "
      "%.1e -> %.1e rad/s, |b_a| error %.3f -> %.3f m/s^2, mean NEES pose+vel %.2f (dof 9), "
      "log-lambda %.2f (dof 1), VO accepted %ld gated %ld\n",
      what, 100 * r.lambda_rel_error, r.position_rmse, r.worst_position, r.gyro_bias_error0,
      r.gyro_bias_error, r.accel_bias_error0, r.accel_bias_error, r.nees9, r.nees_scale,
      r.counters.vo_accepted, r.counters.vo_gated);
}

TEST(EkfFusion, NoiseFreeInputsGiveTheTruth) {
  // Ideal IMU and exact VO motions (still claiming their covariance). From
  // the true lambda the filter follows the flight to the integrator's error;
  // from a 2x wrong lambda it finds lambda, and what the transient leaves in
  // the (unobservable) position stays: a few centimetres (more while the
  // scale_min_snr guard waits for motions it can trust).
  RunConfig cfg;
  cfg.ideal = true;
  cfg.lambda_init = cfg.lambda_true;
  const RunResult exact = run_fused(cfg);
  print("office, noise-free inputs, true lambda", exact);
  EXPECT_LT(std::abs(exact.lambda_rel_error), 1e-4);
  EXPECT_LT(exact.worst_position, 2e-3);
  EXPECT_LT(exact.gyro_bias_error, 1e-5);
  EXPECT_LT(exact.accel_bias_error, 1e-4);
  cfg.lambda_init = 2 * cfg.lambda_true;
  const RunResult off = run_fused(cfg);
  print("office, noise-free inputs, lambda 2x off", off);
  EXPECT_LT(std::abs(off.lambda_rel_error), 3e-3);
  EXPECT_LT(off.position_rmse, 0.05);
  EXPECT_LT(off.worst_position, 0.20);
  EXPECT_LT(off.gyro_bias_error, 1e-4);
  EXPECT_LT(off.accel_bias_error, 1e-3);
  EXPECT_EQ(off.counters.vo_gated, 0);
}

TEST(EkfFusion, ScaleBiasesAndPoseConvergeOnANoisyFlight) {
  double nees9 = 0, nees_s = 0;
  const unsigned seeds[] = {7, 8, 9, 10, 11};
  for (unsigned seed : seeds) {
    RunConfig cfg;
    cfg.seed = seed;
    const RunResult r = run_fused(cfg);
    print(("office, seed " + std::to_string(seed)).c_str(), r);
    EXPECT_TRUE(r.always_finite);
    EXPECT_LT(std::abs(r.lambda_rel_error), 0.03) << seed;  // started 100 % off
    EXPECT_LT(r.gyro_bias_error, 0.5 * r.gyro_bias_error0) << seed;
    EXPECT_LT(r.accel_bias_error, 0.2 * r.accel_bias_error0) << seed;
    // Position is unobservable: what the first seconds (lambda still off)
    // leave stays. 0.25 m is 1.3 % of the 19.4 m flight.
    EXPECT_LT(r.position_rmse, 0.25) << seed;
    EXPECT_LT(r.counters.vo_gated, 10) << seed;
    nees9 += r.nees9 / std::size(seeds);
    nees_s += r.nees_scale / std::size(seeds);
  }
  std::printf(
      "[ figures  ] mean NEES over 5 runs: pose+vel %.2f (expect 9), log-lambda %.2f "
      "(expect 1)\n",
      nees9, nees_s);
  // Consistent within a factor of ~2.5 (one trajectory, correlated frames)
  // for pose and velocity; lambda is overconfident by ~2.6 after the
  // transient from the 2x wrong start (a linearisation effect, see ekf.hpp).
  EXPECT_GT(nees9, 9.0 / 2.5);
  EXPECT_LT(nees9, 9.0 * 2.5);
  EXPECT_LT(nees_s, 4.0);
}

// ---------------------------------------------------------------------------
// Robustness.

TEST(EkfRobustness, GateRejectsAGrosslyWrongVoMotion) {
  const Flight f = make_flight("office", sim::ImuNoise{}, 3);
  VoSource vo(0.37, 4);
  Ekf ekf;
  const sim::FlightState s0 = f.traj.state(0);
  ekf.initialise(0.0, Eigen::Quaterniond(s0.T_world_body.linear()), s0.T_world_body.translation(),
                 s0.velocity_world, 0.37, EkfInitialSigmas{.log_scale = 0.1});
  std::size_t i = 0;
  double t_prev = 0;
  int good_gated = 0;
  for (double t = 0.05; t < 12.0; t += 0.05) {
    for (; f.imu[i].t <= t; ++i) ekf.propagate(f.imu[i]);
    ekf.propagate_to(t);
    VoMotion z = vo.make(f.traj, t_prev, t);
    const bool corrupt = std::abs(t - 10.0) < 0.01;
    if (corrupt) z.translation += Eigen::Vector3d(0.5, 0, 0);  // ~0.19 m off in one frame
    const EkfState before = ekf.state();
    const VoUpdateResult res = ekf.update(z);
    if (corrupt) {
      EXPECT_FALSE(res.accepted);
      EXPECT_EQ(res.reason, VoStatus::kGated);
      EXPECT_GT(res.chi2, 100.0);
      EXPECT_EQ(ekf.state().p, before.p);  // unchanged but for the clone
      EXPECT_EQ(ekf.state().log_scale, before.log_scale);
      EXPECT_EQ(ekf.clone_time(), t);
    } else {
      // A correct motion is gated with probability 0.1 % (chi2(6) quantile).
      EXPECT_TRUE(res.accepted || res.reason == VoStatus::kGated)
          << t << " " << to_string(res.reason);
      good_gated += res.accepted ? 0 : 1;
    }
    t_prev = t;
  }
  EXPECT_LE(good_gated, 2);
  EXPECT_EQ(ekf.counters().vo_gated, good_gated + 1);

  // Other refusals: the reason says why and the state stays finite.
  const double t = ekf.time();
  VoMotion z = vo.make(f.traj, t_prev, t + 0.05);
  z.t_prev = t_prev - 0.05;  // not the clone's stamp
  EXPECT_EQ(ekf.update(z).reason, VoStatus::kCloneMismatch);
  t_prev = ekf.clone_time();
  z = vo.make(f.traj, t_prev, t_prev + 0.05);
  z.translation.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ekf.update(z).reason, VoStatus::kBadMeasurement);
  t_prev = ekf.clone_time();
  z = vo.make(f.traj, t_prev, t_prev + 0.05);
  z.covariance(2, 2) = -1.0;
  EXPECT_EQ(ekf.update(z).reason, VoStatus::kBadMeasurement);
  z = vo.make(f.traj, t_prev - 1.0, t_prev - 0.5);
  EXPECT_EQ(ekf.update(z).reason, VoStatus::kStale);
  // A missing frame: reclone, then the next motion fits again.
  ekf.propagate_to(ekf.time() + 0.05);
  ekf.reclone();
  t_prev = ekf.clone_time();
  EXPECT_TRUE(ekf.update(vo.make(f.traj, t_prev, t_prev + 0.05)).accepted);
  EXPECT_EQ(ekf.counters().vo_rejected_other, 4);
  EXPECT_TRUE(ekf.state().all_finite());
}

TEST(EkfRobustness, NonFiniteOutlierAndOutOfOrderImuSamplesAreIgnored) {
  const Flight f = make_flight("office", sim::ImuNoise{}, 5);
  const sim::FlightState s0 = f.traj.state(0);
  const Eigen::Quaterniond q0(s0.T_world_body.linear());
  Ekf clean, dirty;
  clean.initialise(0.0, q0, s0.T_world_body.translation(), s0.velocity_world, 0.5);
  dirty.initialise(0.0, q0, s0.T_world_body.translation(), s0.velocity_world, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 2000; ++k) {
    const ImuSample& m = f.imu[k];
    ASSERT_EQ(clean.propagate(m), ImuStatus::kAccepted);
    if (k % 100 == 50) {
      ImuSample bad = f.imu[k + 1];
      bad.t -= 0.001;  // between m and the next sample, so its stamp matters
      bad.gyro.x() = nan;
      EXPECT_EQ(dirty.propagate(bad), ImuStatus::kNonFinite);
      bad = f.imu[k + 1];
      bad.t -= 0.001;
      bad.accel.z() = inf;
      EXPECT_EQ(dirty.propagate(bad), ImuStatus::kNonFinite);
      bad = f.imu[k + 1];
      bad.t = nan;
      EXPECT_EQ(dirty.propagate(bad), ImuStatus::kNonFinite);
      bad = f.imu[k + 1];
      bad.t -= 0.001;
      bad.gyro = Eigen::Vector3d(40, 0, 0);  // above 35 rad/s
      EXPECT_EQ(dirty.propagate(bad), ImuStatus::kOutlier);
      bad.gyro = f.imu[k + 1].gyro;
      bad.accel = Eigen::Vector3d(0, 0, 200);  // above 16 g
      EXPECT_EQ(dirty.propagate(bad), ImuStatus::kOutlier);
    }
    EXPECT_EQ(dirty.propagate(m), ImuStatus::kAccepted);
    if (k % 100 == 60) {
      EXPECT_EQ(dirty.propagate(f.imu[k - 3]), ImuStatus::kOutOfOrder);
    }
  }
  // Exactly the clean run: rejected samples never touched the state.
  EXPECT_EQ(dirty.state().p, clean.state().p);
  EXPECT_EQ(dirty.state().q.coeffs(), clean.state().q.coeffs());
  EXPECT_EQ(dirty.covariance(), clean.covariance());
  EXPECT_EQ(dirty.counters().imu_non_finite, 60);
  EXPECT_EQ(dirty.counters().imu_outliers, 40);
  EXPECT_EQ(dirty.counters().imu_out_of_order, 20);
  EXPECT_EQ(dirty.counters().imu_accepted, 2000);
  EXPECT_EQ(dirty.counters().imu_gaps, 0);
}

TEST(EkfRobustness, HalfSecondImuGapIsBridged) {
  RunConfig with_gap;
  with_gap.seed = 7;
  with_gap.gap_start = 12.0;
  with_gap.gap_end = 12.5;
  const RunResult g = run_fused(with_gap);
  RunConfig no_gap = with_gap;
  no_gap.gap_start = no_gap.gap_end;  // the same run without the gap
  const RunResult n = run_fused(no_gap);
  print("office, 0.5 s IMU gap at 12 s", g);
  EXPECT_TRUE(g.always_finite);
  EXPECT_EQ(g.counters.imu_gaps, 1);
  EXPECT_EQ(n.counters.imu_gaps, 0);
  // The held sample is an honest guess: the covariance says so.
  std::printf("[ figures  ] velocity sigma at the gap's end %.3f m/s (%.3f without the gap)\n",
              g.gap_velocity_sigma, n.gap_velocity_sigma);
  EXPECT_GT(g.gap_velocity_sigma, 2.0 * n.gap_velocity_sigma);
  EXPECT_LT(g.position_rmse, n.position_rmse + 0.1);
  EXPECT_LT(std::abs(g.lambda_rel_error), 0.03);
  EXPECT_LT(g.counters.vo_gated, 10);

  // Without any VO, a gap with no sample at all holds "at rest": finite.
  Ekf ekf;
  ekf.initialise(0.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                 Eigen::Vector3d::Zero(), 1.0);
  ASSERT_TRUE(ekf.propagate_to(0.5));
  EXPECT_EQ(ekf.counters().imu_gaps, 1);
  EXPECT_LT(ekf.position().norm(), 1e-9);
  EXPECT_TRUE(ekf.covariance().allFinite());
  EXPECT_FALSE(ekf.propagate_to(0.2));  // the past
}

TEST(EkfScale, InsignificantVoTranslationsLeaveTheScaleAlone) {
  // Hovering: every VO translation is noise, which says nothing about
  // lambda; the filter keeps its guess (and its uncertainty only grows by
  // the scale random walk) instead of explaining the noise by lambda.
  const sim::FlightTrajectory hover([](double) { return sim::Waypoint{{0, 0, 1}, 0.3}; }, 10.0);
  const auto imu = sim::synthesize_imu(hover, 200.0, sim::ImuNoise{}, 3);
  VoSource vo(0.37, 9);
  Ekf ekf;
  ekf.initialise(0.0, Eigen::Quaterniond(hover.attitude(0)), hover.position(0),
                 Eigen::Vector3d::Zero(), 0.74);
  std::size_t i = 0;
  double t_prev = 0;
  for (double t = 0.05; t <= 10.0; t += 0.05) {
    for (; i < imu.size() && imu[i].t <= t; ++i)
      ekf.propagate({imu[i].t, imu[i].gyro, imu[i].accel});
    ekf.propagate_to(t);
    EXPECT_TRUE(ekf.update(vo.make(hover, t_prev, t)).accepted);
    t_prev = t;
  }
  EXPECT_DOUBLE_EQ(ekf.scale(), 0.74);
  const double walk = ekf.options().log_scale_random_walk;
  EXPECT_NEAR(ekf.log_scale_sigma(), std::sqrt(1.0 + walk * walk * ekf.time()), 1e-9);
  EXPECT_LT(ekf.position().norm() - 1.0, 0.05);  // still hovering at 1 m
  EXPECT_LT(ekf.velocity().norm(), 0.05);
}

TEST(EkfScale, ResetScaleFollowsAVoRestartWithANewScale) {
  RunConfig cfg;
  cfg.seed = 8;
  cfg.reset_at = 20.0;
  cfg.lambda_after_reset = 1.3;
  const RunResult r = run_fused(cfg);
  print("office, VO restart at 20 s, lambda 0.37 -> 1.3", r);
  EXPECT_TRUE(r.always_finite);
  EXPECT_LT(std::abs(r.lambda_rel_error), 0.03);
  EXPECT_LT(r.position_rmse, 0.30);
  EXPECT_THROW(Ekf().reset_scale(0.0, 1.0), Error);
  EXPECT_THROW(Ekf().reset_scale(1.0, -1.0), Error);
}

// ---------------------------------------------------------------------------
// Options and cost.

TEST(EkfOptions, ValidateReturnsTheFirstProblemWithOwnerAndValue) {
  EkfOptions o;
  EXPECT_EQ(o.validate(), "");
  o.gyro_noise_density = -1;
  EXPECT_EQ(o.validate(), "ekf.gyro_noise_density = -1: must be >= 0");
  EXPECT_EQ(o.validate("run.ekf"), "run.ekf.gyro_noise_density = -1: must be >= 0");
  o = {};
  o.max_gyro = 0;
  EXPECT_EQ(o.validate(), "ekf.max_gyro = 0: must be > 0");
}

TEST(EkfOptions, InvalidFieldsAreNamed) {
  auto message = [](EkfOptions o) {
    try {
      Ekf ekf(o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EkfOptions o;
  o.gyro_noise_density = -1;
  EXPECT_NE(message(o).find("gyro_noise_density"), std::string::npos);
  o = {};
  o.gap_accel_noise_density = -0.5;
  EXPECT_NE(message(o).find("gap_accel_noise_density"), std::string::npos);
  o = {};
  o.chi2_gate = std::nan("");
  EXPECT_NE(message(o).find("chi2_gate"), std::string::npos);
  o = {};
  o.gravity.z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(o).find("gravity"), std::string::npos);
  EXPECT_EQ(message(EkfOptions{}), "");
  Ekf ekf;
  EXPECT_THROW(ekf.initialise(0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(), 0.0),
               Error);
  EXPECT_THROW(ekf.initialise(0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(), 1.0, EkfInitialSigmas{.velocity = -1}),
               Error);
  EXPECT_FALSE(ekf.initialised());
  EXPECT_EQ(ekf.propagate(ImuSample{}), ImuStatus::kNotInitialised);
  EXPECT_EQ(ekf.update(VoMotion{}).reason, VoStatus::kNotInitialised);
}

// Speed is measured in bench/ekf_bench.cpp (build/bench/ekf_bench), not here:
// this checks that the same long runs are accepted and keep a valid covariance.
TEST(EkfPropagation, LongRunsOfSamplesAndUpdatesAreAccepted) {
  const Flight f = make_flight("office", sim::ImuNoise{}, 6);
  Ekf ekf;
  ekf.initialise(0.0, Eigen::Quaterniond(f.traj.attitude(0)), f.traj.position(0),
                 Eigen::Vector3d::Zero(), 1.0);
  for (const ImuSample& m : f.imu) ASSERT_EQ(ekf.propagate(m), ImuStatus::kAccepted);
  EXPECT_EQ(ekf.counters().imu_rejected(), 0);
  VoMotion z;
  ekf.reclone();
  z.t_prev = ekf.clone_time();
  z.covariance *= 1e6;  // uninformative, always accepted
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    z.t = z.t_prev + 1e-3;
    ASSERT_TRUE(ekf.propagate_to(z.t));
    ekf.update(z);
    z.t_prev = z.t;
  }
  EXPECT_EQ(ekf.counters().vo_accepted, n);
  const EkfCovariance& P = ekf.covariance();
  EXPECT_TRUE(P.allFinite());
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace aploop::vo
