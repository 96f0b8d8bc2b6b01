// IMU preintegration against the simulator's exact trajectories, the bias
// Jacobians against re-integration, the covariance against Monte Carlo and
// the residual Jacobians against central differences.
#include "aploop/vo/imu_preintegration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::vo {
namespace {

const Eigen::Vector3d kGravity(0, 0, -sim::kGravity);

struct PreintFlight {
  sim::FlightTrajectory traj;
  explicit PreintFlight(const char* scene)
      : traj([&] {
          const auto spec = sim::make_scene(scene, sim::Preset::kFull, 4, false);
          return sim::FlightTrajectory(spec.design, spec.duration);
        }()) {}
  [[nodiscard]] std::vector<ImuSample> imu(double rate_hz, const Eigen::Vector3d& bg,
                                           const Eigen::Vector3d& ba) const {
    std::vector<ImuSample> out;
    for (const auto& m : sim::synthesize_imu(traj, rate_hz, sim::ImuNoise::none(), 1)) {
      out.push_back({m.t, m.gyro + bg, m.accel + ba});
    }
    return out;
  }
  [[nodiscard]] NavState state(double t, const Eigen::Vector3d& bg = Eigen::Vector3d::Zero(),
                               const Eigen::Vector3d& ba = Eigen::Vector3d::Zero()) const {
    const sim::FlightState s = traj.state(t);
    return {s.T_world_body.linear(), s.velocity_world, s.T_world_body.translation(), bg, ba};
  }
};

// Errors of the preintegrated deltas against the true ones over [t0, t1].
struct DeltaError {
  double rot = 0, vel = 0, pos = 0;
};

DeltaError delta_error(const PreintFlight& f, const std::vector<ImuSample>& imu, double t0,
                       double t1, const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) {
  const auto pre = ImuPreintegration::between(imu, t0, t1, bg, ba);
  const NavState i = f.state(t0), j = f.state(t1);
  const double dt = t1 - t0;
  const Eigen::Matrix3d dR = i.R.transpose() * j.R;
  const Eigen::Vector3d dv = i.R.transpose() * (j.v - i.v - kGravity * dt);
  const Eigen::Vector3d dp = i.R.transpose() * (j.p - i.p - i.v * dt - 0.5 * kGravity * dt * dt);
  EXPECT_NEAR(pre.dt(), dt, 1e-12);
  return {so3::log(Eigen::Matrix3d(dR.transpose() * pre.delta_R())).norm(),
          (pre.delta_v() - dv).norm(), (pre.delta_p() - dp).norm()};
}

TEST(ImuPreintegration, MatchesTheSimulatedFlightAndConvergesAtSecondOrder) {
  // The urban canyon turns and accelerates hardest of the catalogue's flights.
  const PreintFlight f("urban-canyon");
  const Eigen::Vector3d bg(0.004, -0.003, 0.006), ba(0.05, -0.08, 0.03);
  const auto imu200 = f.imu(200, bg, ba), imu400 = f.imu(400, bg, ba);
  DeltaError worst200, worst400;
  for (double t0 = 2.0013; t0 + 1.0 < f.traj.duration(); t0 += 7.0) {
    const double t1 = t0 + 1.0;  // a one-second keyframe interval, off the sample grid
    const DeltaError e2 = delta_error(f, imu200, t0, t1, bg, ba);
    const DeltaError e4 = delta_error(f, imu400, t0, t1, bg, ba);
    worst200 = {std::max(worst200.rot, e2.rot), std::max(worst200.vel, e2.vel),
                std::max(worst200.pos, e2.pos)};
    worst400 = {std::max(worst400.rot, e4.rot), std::max(worst400.vel, e4.vel),
                std::max(worst400.pos, e4.pos)};
  }
  std::printf(
      "[ figures  ] 1 s preintegration, worst error at 200 Hz: %.2e rad %.2e m/s %.2e m;"
      " at 400 Hz: %.2e rad %.2e m/s %.2e m\n",
      worst200.rot, worst200.vel, worst200.pos, worst400.rot, worst400.vel, worst400.pos);
  // The midpoint rule is second order: doubling the rate divides the error
  // by about 4; 2.5 leaves room for the end pieces off the sample grid and
  // still fails a first-order scheme (ratio 2).
  EXPECT_GT(worst200.vel / worst400.vel, 2.5);
  EXPECT_GT(worst200.pos / worst400.pos, 2.5);
  // Absolute: far below what one keyframe interval of MEMS noise gives
  // (accel 3.9e-3 m/s^2/sqrt(Hz) -> 4e-3 m/s over 1 s).
  EXPECT_LT(worst200.rot, 1e-4);
  EXPECT_LT(worst200.vel, 4e-4);
  EXPECT_LT(worst200.pos, 2e-4);
}

TEST(ImuPreintegration, ResidualVanishesAtTheTruth) {
  const PreintFlight f("office");
  const Eigen::Vector3d bg(0.004, -0.003, 0.006), ba(0.05, -0.08, 0.03);
  const auto imu = f.imu(200, bg, ba);
  for (double t0 = 3.0; t0 + 0.5 < f.traj.duration(); t0 += 9.0) {
    const auto pre = ImuPreintegration::between(imu, t0, t0 + 0.5, bg, ba);
    const auto res = pre.residual(f.state(t0, bg, ba), f.state(t0 + 0.5), kGravity);
    EXPECT_LT(res.r.segment<3>(0).norm(), 1e-5) << t0;
    EXPECT_LT(res.r.segment<3>(3).norm(), 1e-4) << t0;
    EXPECT_LT(res.r.segment<3>(6).norm(), 1e-4) << t0;
    // A state moved by 1 cm or a velocity off by 1 cm/s is seen.
    NavState j = f.state(t0 + 0.5);
    j.p.x() += 0.01;
    EXPECT_GT(pre.residual(f.state(t0, bg, ba), j, kGravity).r.segment<3>(6).norm(), 9e-3);
    // Built from the deltas themselves, the residual is zero to round-off.
    const NavState i = f.state(t0, bg, ba);
    NavState jj;
    const double dt = pre.dt();
    jj.R = i.R * pre.delta_R();
    jj.v = i.v + kGravity * dt + i.R * pre.delta_v();
    jj.p = i.p + i.v * dt + 0.5 * kGravity * dt * dt + i.R * pre.delta_p();
    EXPECT_LT(pre.residual(i, jj, kGravity).r.norm(), 1e-12);
  }
}

TEST(ImuPreintegration, FirstOrderBiasUpdateErrorShrinksQuadratically) {
  const PreintFlight f("urban-canyon");
  const auto imu = f.imu(200, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double t0 = 12.0, t1 = 13.0;
  const Eigen::Vector3d bg0(0.002, 0.001, -0.003), ba0(0.02, -0.01, 0.04);
  const auto pre = ImuPreintegration::between(imu, t0, t1, bg0, ba0);
  const Eigen::Vector3d dir_g(0.6, -0.8, 0.5), dir_a(-0.3, 0.7, 0.9);
  double prev[3] = {0, 0, 0};
  for (double eps : {0.04, 0.02, 0.01}) {
    const Eigen::Vector3d bg = bg0 + eps * dir_g, ba = ba0 + 10 * eps * dir_a;
    const auto re = ImuPreintegration::between(imu, t0, t1, bg, ba);
    const double er =
        so3::log(Eigen::Matrix3d(re.delta_R().transpose() * pre.corrected_R(bg))).norm();
    const double ev = (re.delta_v() - pre.corrected_v(bg, ba)).norm();
    const double ep = (re.delta_p() - pre.corrected_p(bg, ba)).norm();
    // Without the update the error is first order and much larger.
    EXPECT_LT(ev, 0.2 * (re.delta_v() - pre.delta_v()).norm()) << eps;
    EXPECT_LT(ep, 0.2 * (re.delta_p() - pre.delta_p()).norm()) << eps;
    EXPECT_LT(er, 0.2 * so3::log(Eigen::Matrix3d(re.delta_R().transpose() * pre.delta_R())).norm())
        << eps;
    if (prev[0] > 0) {
      std::printf("[ figures  ] bias step %.2f: error ratio R %.2f v %.2f p %.2f\n", eps,
                  prev[0] / er, prev[1] / ev, prev[2] / ep);
      // Halving the bias step quarters a second-order error (3 allows for
      // the third-order terms at the largest step).
      EXPECT_GT(prev[0] / er, 3.0);
      EXPECT_GT(prev[1] / ev, 3.0);
      EXPECT_GT(prev[2] / ep, 3.0);
    }
    prev[0] = er;
    prev[1] = ev;
    prev[2] = ep;
  }
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  // White noise on every sample held over its step is the model the
  // covariance propagates; the normalised squared error e^T S^-1 e of the
  // 9-vector then averages to 9 with a standard error sqrt(18 / runs).
  const PreintFlight f("urban-canyon");
  const auto imu = f.imu(200, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  PreintegrationNoise noise;
  const double dt = 0.005;
  std::vector<ImuSample> window;
  for (const auto& s : imu) {
    if (s.t >= 12.0 && s.t < 13.0) window.push_back(s);
  }
  auto run = [&](std::mt19937_64* rng) {
    ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), noise);
    std::normal_distribution<double> n01;
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    auto nvec = [&]() -> Eigen::Vector3d {
      if (!rng) return Eigen::Vector3d::Zero();
      const double z = n01(*rng), y = n01(*rng), x = n01(*rng);
      return {x, y, z};
    };
    for (const auto& s : window) {
      const Eigen::Vector3d accel_noise = nvec(), gyro_noise = nvec();  // x86-64's order
      pre.integrate(s.gyro + noise.gyro_noise_density / std::sqrt(dt) * gyro_noise,
                    s.accel + noise.accel_noise_density / std::sqrt(dt) * accel_noise, dt);
    }
    return pre;
  };
  const ImuPreintegration clean = run(nullptr);
  const Eigen::LLT<Matrix9d> llt(clean.covariance());
  ASSERT_EQ(llt.info(), Eigen::Success);
  std::mt19937_64 rng(11);
  const int runs = 600;
  double nees = 0;
  Matrix9d sample = Matrix9d::Zero();
  for (int k = 0; k < runs; ++k) {
    const ImuPreintegration noisy = run(&rng);
    Vector9d e;
    e.segment<3>(0) = so3::log(Eigen::Matrix3d(clean.delta_R().transpose() * noisy.delta_R()));
    e.segment<3>(3) = noisy.delta_v() - clean.delta_v();
    e.segment<3>(6) = noisy.delta_p() - clean.delta_p();
    nees += e.dot(llt.solve(e));
    sample += e * e.transpose();
  }
  nees /= runs;
  sample /= runs;
  std::printf(
      "[ figures  ] preintegration NEES %.2f (9 expected), sigma_p predicted %.2e m,"
      " Monte Carlo %.2e m\n",
      nees, std::sqrt(clean.covariance().diagonal().tail<3>().sum()),
      std::sqrt(sample.diagonal().tail<3>().sum()));
  EXPECT_NEAR(nees, 9.0, 5.0 * std::sqrt(18.0 / runs));
  // Each variance within 5 standard errors of a sample variance (sqrt(2/runs)).
  for (int d = 0; d < 9; ++d) {
    EXPECT_NEAR(sample(d, d) / clean.covariance()(d, d), 1.0, 5.0 * std::sqrt(2.0 / runs)) << d;
  }
}

NavState perturbed(const NavState& s, const Eigen::Matrix<double, 15, 1>& d) {
  NavState o = s;
  o.R = s.R * so3::exp(d.segment<3>(0));
  o.v += d.segment<3>(3);
  o.p += d.segment<3>(6);
  o.bg += d.segment<3>(9);
  o.ba += d.segment<3>(12);
  return o;
}

TEST(ImuPreintegration, ResidualJacobiansMatchCentralDifferences) {
  const PreintFlight f("urban-canyon");
  const auto imu = f.imu(200, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const auto pre = ImuPreintegration::between(imu, 20.0, 21.0, Eigen::Vector3d(0.001, 0, 0),
                                              Eigen::Vector3d(0, 0.02, 0));
  // Away from the truth and the bias linearisation point, so every term of
  // the Jacobians is exercised.
  NavState i = f.state(20.0, Eigen::Vector3d(0.01, -0.02, 0.015), Eigen::Vector3d(0.1, 0.05, -0.2));
  NavState j = f.state(21.0);
  i.R = i.R * so3::exp(Eigen::Vector3d(0.05, -0.03, 0.08));
  j.R = j.R * so3::exp(Eigen::Vector3d(-0.04, 0.06, 0.02));
  i.v += Eigen::Vector3d(0.3, -0.2, 0.1);
  j.p += Eigen::Vector3d(0.2, 0.1, -0.3);
  const auto res = pre.residual(i, j, kGravity);
  const double h = 1e-6;
  Matrix9x15d Ni, Nj;
  for (int c = 0; c < 15; ++c) {
    Eigen::Matrix<double, 15, 1> d = Eigen::Matrix<double, 15, 1>::Zero();
    d(c) = h;
    Ni.col(c) = (pre.residual(perturbed(i, d), j, kGravity).r -
                 pre.residual(perturbed(i, -d), j, kGravity).r) /
                (2 * h);
    Nj.col(c) = (pre.residual(i, perturbed(j, d), kGravity).r -
                 pre.residual(i, perturbed(j, -d), kGravity).r) /
                (2 * h);
  }
  EXPECT_LT((Ni - res.J_i).cwiseAbs().maxCoeff(), 1e-6) << "numeric\n"
                                                        << Ni << "\nanalytic\n"
                                                        << res.J_i;
  EXPECT_LT((Nj - res.J_j).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ImuPreintegration, RejectsBadInput) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_THROW(ImuPreintegration::between({}, 0.0, 1.0, zero, zero), Error);
  std::vector<ImuSample> s{{0.0, {0, 0, 0}, {0, 0, 9.81}}, {0.01, {0, 0, 0}, {0, 0, 9.81}}};
  EXPECT_THROW(ImuPreintegration::between(s, 1.0, 0.5, zero, zero), Error);
  PreintegrationNoise bad;
  bad.gyro_noise_density = -1;
  EXPECT_EQ(bad.validate(), "preintegration.gyro_noise_density = -1: must be >= 0");
  EXPECT_THROW(ImuPreintegration(zero, zero, bad), Error);
}

}  // namespace
}  // namespace aploop::vo
