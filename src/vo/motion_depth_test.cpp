#include "aploop/vo/motion_depth.hpp"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <random>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/lie.hpp"
#include "reprojection_cost.hpp"
#include "test_pose.hpp"

namespace aploop::vo {
namespace {

// Central differences of a cost function's residual with respect to one
// parameter block.
Eigen::MatrixXd numeric_jacobian(const ceres::CostFunction& cost, std::vector<double*> params,
                                 int block, int size) {
  Eigen::MatrixXd J(2, size);
  for (int k = 0; k < size; ++k) {
    const double h = 1e-6;
    const double old = params[block][k];
    double rp[2], rm[2];
    params[block][k] = old + h;
    cost.Evaluate(params.data(), rp, nullptr);
    params[block][k] = old - h;
    cost.Evaluate(params.data(), rm, nullptr);
    params[block][k] = old;
    J(0, k) = (rp[0] - rm[0]) / (2 * h);
    J(1, k) = (rp[1] - rm[1]) / (2 * h);
  }
  return J;
}

using testing::pose_of;

// One feature of the cost tests: anchor, an older fixed frame, the predicted
// current frame, a bearing the camera sees (a pixel in the annulus) and an
// observation.
struct CostSetup {
  camera::MountedCamera cam = camera::make_camera("cata480");
  Eigen::Isometry3d anchor = pose_of({0.05, -0.1, 0.3}, {0.2, -0.1, 0.05});
  Eigen::Isometry3d older = pose_of({0.02, 0.05, 0.1}, {0.35, 0.0, 0.1});
  Eigen::Isometry3d predicted = pose_of({-0.04, 0.08, 0.25}, {0.5, 0.1, 0.0});
  camera::Bearing bearing = cam.model->unproject({330.0, 200.0});
  Eigen::Vector2d obs{320.0, 210.0};
};

TEST(ReprojectionCost, AnalyticJacobiansMatchNumeric) {
  const CostSetup c;
  const auto& [cam, anchor, older, predicted, bearing, obs] = c;
  ASSERT_TRUE(bearing.valid);
  double rho = 0.4;
  {
    FixedFrameCost cost(*cam.model, anchor, bearing.bearing, older, obs, 0.7);
    double r[2], jr[2];
    double* jac[1] = {jr};
    std::vector<double*> params = {&rho};
    cost.Evaluate(params.data(), r, jac);
    const auto num = numeric_jacobian(cost, params, 0, 1);
    EXPECT_NEAR(jr[0], num(0, 0), 1e-5 * (1 + std::abs(num(0, 0))));
    EXPECT_NEAR(jr[1], num(1, 0), 1e-5 * (1 + std::abs(num(1, 0))));
  }
  {
    CurrentFrameCost cost(*cam.model, anchor, bearing.bearing, predicted, obs, 0.7);
    // At a non-zero increment, where the right Jacobian matters.
    double w[3] = {0.1, -0.2, 0.15}, dt[3] = {0.03, -0.02, 0.01};
    double r[2], jw[6], jt[6], jr[2];
    double* jac[3] = {jw, jt, jr};
    std::vector<double*> params = {w, dt, &rho};
    ASSERT_TRUE(cost.Evaluate(params.data(), r, jac));
    ASSERT_LT(std::abs(r[0]), kInvalidResidual);
    const double* analytic[3] = {jw, jt, jr};
    const int sizes[3] = {3, 3, 1};
    for (int b = 0; b < 3; ++b) {
      const auto num = numeric_jacobian(cost, params, b, sizes[b]);
      for (int row = 0; row < 2; ++row) {
        for (int c = 0; c < sizes[b]; ++c) {
          const double a = analytic[b][row * sizes[b] + c];
          EXPECT_NEAR(a, num(row, c), 1e-5 * (1 + std::abs(num(row, c))))
              << "block " << b << " row " << row << " col " << c;
        }
      }
    }
  }
}

// Ceres' own check of the analytic Jacobians (central differences of its
// NumericDiff, relative error per entry), at several rho and increments.
TEST(ReprojectionCost, CeresGradientCheckerAcceptsBothCosts) {
  const CostSetup c;
  const auto& [cam, anchor, older, predicted, bearing, obs] = c;
  ASSERT_TRUE(bearing.valid);
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  for (double rho : {0.05, 0.4, 1.5}) {
    const FixedFrameCost fixed(*cam.model, anchor, bearing.bearing, older, obs, 0.7);
    const ceres::GradientChecker fixed_checker(&fixed, no_manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    const double* fixed_params[1] = {&rho};
    EXPECT_TRUE(fixed_checker.Probe(fixed_params, 1e-6, &results))
        << "rho " << rho << ": " << results.error_log;

    const CurrentFrameCost current(*cam.model, anchor, bearing.bearing, predicted, obs, 0.7);
    const ceres::GradientChecker current_checker(&current, no_manifolds, numeric);
    for (const Eigen::Vector3d& w : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, -0.2, 0.15)}) {
      const Eigen::Vector3d dt(0.03, -0.02, 0.01);
      const double* params[3] = {w.data(), dt.data(), &rho};
      EXPECT_TRUE(current_checker.Probe(params, 1e-6, &results))
          << "rho " << rho << ", w " << w.transpose() << ": " << results.error_log;
      EXPECT_LT(std::abs(results.residuals[0]), kInvalidResidual);
    }
  }
}

TEST(ReprojectionCost, InvalidProjectionIsFiniteWithZeroJacobian) {
  const auto cam = camera::make_camera("cata480");
  // A bearing straight along the mirror axis: outside the annulus (the camera's own reflection).
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  FixedFrameCost cost(*cam.model, identity, Eigen::Vector3d::UnitZ(), identity, {240, 240}, 1.0);
  double rho = 1.0, r[2], jr[2];
  double* jac[1] = {jr};
  const double* params[1] = {&rho};
  cost.Evaluate(params, r, jac);
  EXPECT_EQ(r[0], kInvalidResidual);
  EXPECT_EQ(jr[0], 0.0);
  EXPECT_EQ(jr[1], 0.0);
}

// A synthetic window: points seen by the anchor frame, observed in two fixed
// older frames and the current frame, with pixel noise.
struct Window {
  std::vector<Eigen::Isometry3d> fixed;  // frames 0 (anchor), 1, 2
  Eigen::Isometry3d current = Eigen::Isometry3d::Identity();
  std::vector<WindowFeature> features;
  std::vector<double> true_rho;
};

Window make_window(const camera::CameraModel& cam, const Eigen::Isometry3d& current,
                   double noise_px, unsigned seed, int count = 120) {
  Window win;
  win.fixed = {Eigen::Isometry3d::Identity(), pose_of({0.0, 0.0, 0.02}, {0.05, 0.0, 0.0}),
               pose_of({0.0, 0.0, 0.04}, {0.1, 0.01, 0.0})};
  win.current = current;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 480.0), depth(1.0, 6.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  win.features.reserve(count);
  while (static_cast<int>(win.features.size()) < count) {
    // Draws in a fixed order, y first: C++ leaves the order of constructor
    // arguments unspecified (GCC evaluated Vector2d(u(rng), u(rng)) last to
    // first on x86-64, first to last on aarch64, so the Pi build tested
    // another window). y first keeps the window the bounds were set on.
    const double py = u(rng), px_x = u(rng);
    const Eigen::Vector2d px(px_x, py);
    const auto b = cam.unproject(px);
    if (!b.valid) continue;
    const double d = depth(rng);
    const Eigen::Vector3d p_world = win.fixed[0] * (b.bearing * d);
    WindowFeature f;
    f.T_world_anchor = win.fixed[0];
    f.anchor_bearing = b.bearing;
    bool seen = true;
    std::vector<Eigen::Vector2d> pixels;
    for (int j = 1; j < 4 && seen; ++j) {
      const Eigen::Isometry3d& pose = j < 3 ? win.fixed[j] : win.current;
      const auto pr = cam.project(pose.inverse() * (p_world));
      seen = pr.valid;
      const double ny = noise(rng), nx = noise(rng);  // in order, as above
      pixels.push_back(pr.pixel + Eigen::Vector2d(nx, ny));
    }
    if (!seen) continue;
    for (int j = 1; j < 4; ++j) {
      f.observations.push_back({j < 3 ? &win.fixed[j] : nullptr, pixels[j - 1]});
    }
    win.true_rho.push_back(1.0 / d);
    f.inverse_depth = 1.0 / d;
    win.features.push_back(f);
  }
  return win;
}

struct Case {
  const char* name;
  Eigen::Vector3d rotation, translation;
};

class MotionDepthKnownMotion : public ::testing::TestWithParam<Case> {};

TEST_P(MotionDepthKnownMotion, RecoversMotionAndDepths) {
  const auto cam = camera::make_camera("cata480");
  const Case c = GetParam();
  const Eigen::Isometry3d truth = pose_of(c.rotation, c.translation);
  Window win = make_window(*cam.model, truth, 0.5, 7);
  // Rebind the fixed-pose pointers (the vector moved when returned).
  for (auto& f : win.features) {
    f.T_world_anchor = win.fixed[0];
    f.observations[0].T_world_cam = &win.fixed[1];
    f.observations[1].T_world_cam = &win.fixed[2];
  }
  // Depths start 30 % off, the motion at the previous frame (constant position).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> off(0.7, 1.3);
  for (auto& f : win.features) f.inverse_depth *= off(rng);
  MotionDepthOptions options;
  options.max_iterations = 20;
  const auto r = solve_motion_depth(*cam.model, win.fixed[2], win.features, options);
  ASSERT_TRUE(r.ok) << r.failure;
  const double t_err = (r.T_world_cam.translation() - truth.translation()).norm();
  const double r_err = so3::log(r.T_world_cam.linear().transpose() * truth.linear()).norm();
  EXPECT_LT(t_err, 0.01) << c.name;
  EXPECT_LT(r_err, 0.002) << c.name;
  EXPECT_LT(r.final_rms_px, 0.8);
  double rel = 0;
  for (std::size_t i = 0; i < win.features.size(); ++i) {
    rel += std::abs(r.inverse_depth[i] - win.true_rho[i]) / win.true_rho[i];
  }
  EXPECT_LT(rel / static_cast<double>(win.features.size()), 0.1) << c.name;
  // The reported covariance is consistent with the error: within 5 sigma.
  EXPECT_LT(t_err, 5 * std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) + 1e-4);
  EXPECT_GT(r.covariance.diagonal().minCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Motions, MotionDepthKnownMotion,
    ::testing::Values(Case{"zero motion (current = previous)", {0, 0, 0.04}, {0.1, 0.01, 0}},
                      Case{"pure rotation", {0.05, -0.03, 0.3}, {0.1, 0.01, 0}},
                      Case{"pure translation", {0, 0, 0.04}, {0.2, 0.08, 0.05}},
                      Case{"general", {0.02, 0.04, 0.2}, {0.17, -0.05, 0.03}}),
    [](const auto& info) { return std::to_string(info.index); });

TEST(MotionDepth, OutliersAreFlaggedAndDoNotBiasTheMotion) {
  const auto cam = camera::make_camera("cata480");
  const Eigen::Isometry3d truth = pose_of({0.01, 0.0, 0.1}, {0.16, 0.02, 0.0});
  Window win = make_window(*cam.model, truth, 0.5, 11);
  for (auto& f : win.features) {
    f.T_world_anchor = win.fixed[0];
    f.observations[0].T_world_cam = &win.fixed[1];
    f.observations[1].T_world_cam = &win.fixed[2];
  }
  // 15 % gross tracking errors in the current frame.
  for (std::size_t i = 0; i < win.features.size(); i += 7) {
    win.features[i].observations[2].pixel += Eigen::Vector2d(12.0, -9.0);
  }
  const auto r = solve_motion_depth(*cam.model, win.fixed[2], win.features, {});
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_LT((r.T_world_cam.translation() - truth.translation()).norm(), 0.015);
  int flagged = 0;
  for (std::size_t i = 0; i < win.features.size(); i += 7) flagged += r.inlier[i] ? 0 : 1;
  EXPECT_GE(flagged, static_cast<int>((win.features.size() + 6) / 7) - 1);
}

TEST(MotionDepth, TooFewFeaturesFailsWithAReason) {
  const auto cam = camera::make_camera("cata480");
  Window win = make_window(*cam.model, pose_of({0, 0, 0.05}, {0.15, 0, 0}), 0.5, 5, 5);
  for (auto& f : win.features) {
    f.observations[0].T_world_cam = &win.fixed[1];
    f.observations[1].T_world_cam = &win.fixed[2];
  }
  const auto r = solve_motion_depth(*cam.model, win.fixed[2], win.features, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("features"), std::string::npos);
}

}  // namespace
}  // namespace aploop::vo
