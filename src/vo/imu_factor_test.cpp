// The Ceres IMU factor: Jacobians through its quaternion manifold checked by
// ceres::GradientChecker, and a chain of keyframes solved back to the
// simulator's truth from perturbed starts.
#include "imu_factor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <vector>

#include "aploop/core/lie.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::vo {
namespace {

const Eigen::Vector3d kGravity(0, 0, -sim::kGravity);

struct Keyframe {
  std::array<double, 4> q;
  std::array<double, 3> p;
  std::array<double, 9> sb;
};

Keyframe keyframe(const sim::FlightState& s, const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) {
  Keyframe k;
  const Eigen::Quaterniond q(s.T_world_body.linear());
  k.q = {q.x(), q.y(), q.z(), q.w()};
  const Eigen::Vector3d p = s.T_world_body.translation();
  k.p = {p.x(), p.y(), p.z()};
  for (int a = 0; a < 3; ++a) {
    k.sb[static_cast<std::size_t>(a)] = s.velocity_world(a);
    k.sb[static_cast<std::size_t>(3 + a)] = bg(a);
    k.sb[static_cast<std::size_t>(6 + a)] = ba(a);
  }
  return k;
}

struct FactorFlight {
  sim::FlightTrajectory traj;
  std::vector<ImuSample> imu;
  FactorFlight()
      : traj([] {
          const auto spec = sim::make_scene("urban-canyon", sim::Preset::kFull, 4, false);
          return sim::FlightTrajectory(spec.design, spec.duration);
        }()) {
    for (const auto& m : sim::synthesize_imu(traj, 200.0, sim::ImuNoise::none(), 1)) {
      imu.push_back({m.t, m.gyro, m.accel});
    }
  }
};

TEST(ImuFactor, GradientCheckerAcceptsTheJacobiansOnTheManifold) {
  const FactorFlight f;
  const auto pre = ImuPreintegration::between(f.imu, 20.0, 20.5, Eigen::Vector3d(0.001, 0, 0),
                                              Eigen::Vector3d(0, 0.02, 0));
  const ImuFactor factor(pre, kGravity);
  Keyframe i = keyframe(f.traj.state(20.0), Eigen::Vector3d(0.01, -0.02, 0.015),
                        Eigen::Vector3d(0.1, 0.05, -0.2));
  Keyframe j = keyframe(f.traj.state(20.5), Eigen::Vector3d(0.012, -0.018, 0.01),
                        Eigen::Vector3d(0.09, 0.06, -0.21));
  // Away from the truth so that every Jacobian term is exercised.
  const RightQuaternionManifold manifold;
  manifold.Plus(i.q.data(), Eigen::Vector3d(0.05, -0.03, 0.08).data(), i.q.data());
  manifold.Plus(j.q.data(), Eigen::Vector3d(-0.04, 0.06, 0.02).data(), j.q.data());
  i.sb[0] += 0.3;
  j.p[2] -= 0.2;
  const std::vector<const ceres::Manifold*> manifolds = {&manifold, nullptr, nullptr,
                                                         &manifold, nullptr, nullptr};
  ceres::NumericDiffOptions numeric;
  const ceres::GradientChecker checker(&factor, &manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  const double* params[6] = {i.q.data(), i.p.data(), i.sb.data(),
                             j.q.data(), j.p.data(), j.sb.data()};
  // Probe's per-entry relative error flags entries that are zero
  // analytically and 1e-11 numerically; the test compares each block's
  // largest deviation with its largest entry instead, on the same
  // tangent-space Jacobians (analytic times the Plus Jacobian, numeric
  // through Plus).
  checker.Probe(params, 1e-6, &results);
  ASSERT_EQ(results.local_jacobians.size(), 6u);
  for (std::size_t b = 0; b < 6; ++b) {
    const Eigen::MatrixXd& a = results.local_jacobians[b];
    const Eigen::MatrixXd& n = results.local_numeric_jacobians[b];
    const double scale = std::max(1.0, n.cwiseAbs().maxCoeff());
    EXPECT_LT((a - n).cwiseAbs().maxCoeff(), 1e-6 * scale) << "block " << b << "\nanalytic\n"
                                                           << a << "\nnumeric\n"
                                                           << n;
  }
  // The manifold itself: Minus inverts Plus.
  std::array<double, 4> moved;
  const Eigen::Vector3d d(0.2, -0.1, 0.3);
  manifold.Plus(i.q.data(), d.data(), moved.data());
  Eigen::Vector3d back;
  manifold.Minus(moved.data(), i.q.data(), back.data());
  EXPECT_LT((back - d).norm(), 1e-12);
}

TEST(ImuFactor, AChainOfKeyframesSolvesBackToTheTruth) {
  // Five keyframes 0.5 s apart with only IMU factors and the first one held:
  // the others are determined by the IMU, so a Ceres solve from perturbed
  // starts must land on the truth up to the preintegration error.
  const FactorFlight f;
  PreintegrationNoise noise;  // weights: the MEMS densities
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  std::vector<Keyframe> kf, truth;
  for (int k = 0; k < 5; ++k) {
    truth.push_back(keyframe(f.traj.state(30.0 + 0.5 * k), zero, zero));
  }
  kf = truth;
  const RightQuaternionManifold manifold_proto;
  for (std::size_t k = 1; k < kf.size(); ++k) {
    manifold_proto.Plus(kf[k].q.data(), Eigen::Vector3d(0.05, -0.04, 0.1).data(), kf[k].q.data());
    kf[k].p[0] += 0.5;
    kf[k].p[2] -= 0.3;
    kf[k].sb[1] += 0.4;
  }
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  RightQuaternionManifold manifold;
  for (auto& k : kf) {
    problem.AddParameterBlock(k.q.data(), 4, &manifold);
    problem.AddParameterBlock(k.p.data(), 3);
    problem.AddParameterBlock(k.sb.data(), 9);
  }
  for (std::size_t k = 0; k + 1 < kf.size(); ++k) {
    const auto pre =
        ImuPreintegration::between(f.imu, 30.0 + 0.5 * static_cast<double>(k),
                                   30.5 + 0.5 * static_cast<double>(k), zero, zero, noise);
    problem.AddResidualBlock(new ImuFactor(pre, kGravity), nullptr, kf[k].q.data(), kf[k].p.data(),
                             kf[k].sb.data(), kf[k + 1].q.data(), kf[k + 1].p.data(),
                             kf[k + 1].sb.data());
  }
  problem.SetParameterBlockConstant(kf[0].q.data());
  problem.SetParameterBlockConstant(kf[0].p.data());
  problem.SetParameterBlockConstant(kf[0].sb.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  double worst_p = 0, worst_r = 0, worst_v = 0;
  for (std::size_t k = 1; k < kf.size(); ++k) {
    const Eigen::Quaterniond q(kf[k].q[3], kf[k].q[0], kf[k].q[1], kf[k].q[2]);
    const Eigen::Quaterniond qt(truth[k].q[3], truth[k].q[0], truth[k].q[1], truth[k].q[2]);
    worst_r = std::max(worst_r, so3::log(Eigen::Quaterniond(qt.conjugate() * q)).norm());
    worst_p = std::max(worst_p, (Eigen::Map<const Eigen::Vector3d>(kf[k].p.data()) -
                                 Eigen::Map<const Eigen::Vector3d>(truth[k].p.data()))
                                    .norm());
    worst_v = std::max(worst_v, (Eigen::Map<const Eigen::Vector3d>(kf[k].sb.data()) -
                                 Eigen::Map<const Eigen::Vector3d>(truth[k].sb.data()))
                                    .norm());
  }
  std::printf(
      "[ figures  ] IMU-only chain of 5 keyframes: %d iterations, worst error %.1e rad"
      " %.1e m %.1e m/s\n",
      static_cast<int>(summary.iterations.size()), worst_r, worst_p, worst_v);
  // The preintegration error over 0.5 s steps (ImuPreintegration test:
  // 1.1e-4 m and 1.7e-4 m/s per 1 s) accumulated over 2 s of chain.
  EXPECT_LT(worst_r, 1e-4);
  EXPECT_LT(worst_p, 2e-3);
  EXPECT_LT(worst_v, 2e-3);
}

}  // namespace
}  // namespace aploop::vo
