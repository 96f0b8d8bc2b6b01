// Metrics against worked examples with known answers.
#include "aploop/eval/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/eval/association.hpp"
#include "eval_test_util.hpp"

namespace aploop::eval {
namespace {

using testing::transformed;
using testing::wavy_flight;

TEST(Metrics, IdentityGivesZeroErrors) {
  const Trajectory gt = wavy_flight();
  const EvalResult r = evaluate(gt, gt, {});
  ASSERT_EQ(r.status, EvalStatus::ok);
  EXPECT_EQ(r.matched, gt.size());
  EXPECT_LT(r.ate_rmse_m, 1e-12);
  EXPECT_LT(r.final_displacement_m, 1e-12);
  EXPECT_NEAR(r.path_length_m, gt.path_length(), 1e-9);
  EXPECT_LT(r.scale_error_percent, 1e-9);
  ASSERT_EQ(r.rpe.size(), 5u);
  for (const auto& seg : r.rpe) {
    EXPECT_GT(seg.count, 0u);
    EXPECT_LT(seg.trans_rmse_m, 1e-12);
    EXPECT_LT(seg.rot_mean_deg, 1e-5);
  }
}

TEST(Metrics, KnownRigidMotionAndScaleAreRemoved) {
  const Trajectory gt = wavy_flight();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  const Trajectory moved = transformed(gt, R, {5, -3, 2}, 1.0);
  EvalOptions se3;
  EXPECT_LT(evaluate(gt, moved, se3).ate_rmse_m, 1e-9);
  // A monocular estimate at half the scale: Sim(3) recovers s = 2 exactly.
  const Trajectory half = transformed(gt, R, {5, -3, 2}, 0.5);
  EvalOptions sim3;
  sim3.alignment = Alignment::sim3;
  const EvalResult r = evaluate(gt, half, sim3);
  EXPECT_NEAR(r.scale, 2.0, 1e-9);
  EXPECT_LT(r.ate_rmse_m, 1e-9);
  EXPECT_LT(r.final_displacement_m, 1e-9);
  for (const auto& seg : r.rpe) EXPECT_LT(seg.trans_rmse_m, 1e-9);
  // SE(3) on the same data leaves an error and reports the scale error.
  const EvalResult s = evaluate(gt, half, se3);
  EXPECT_GT(s.ate_rmse_m, 0.1);
  EXPECT_NEAR(s.scale_error_percent, 100.0, 1e-6);  // |1 - 2| * 100
}

TEST(Metrics, LinearDriftGivesTheKnownFinalDisplacement) {
  // The estimate drifts 0.3 m along x, growing linearly with time; aligned at
  // the start, the end point is off by exactly 0.3 m.
  const Trajectory gt = wavy_flight(301);
  Trajectory est = gt;
  for (std::size_t k = 0; k < est.size(); ++k) {
    est.poses[k].translation().x() += 0.3 * k / (est.size() - 1.0);
  }
  EvalOptions none;
  none.alignment = Alignment::none;
  const EvalResult r = evaluate(gt, est, none);
  EXPECT_NEAR(r.final_displacement_m, 0.3, 1e-12);
  EXPECT_NEAR(r.drift_percent, 30.0 / gt.path_length(), 1e-9);
  // Mean squared error of a ramp 0..0.3: RMSE = 0.3 * sqrt(sum k^2 / n) / N.
  double sum = 0;
  for (int k = 0; k <= 300; ++k) sum += (0.3 * k / 300) * (0.3 * k / 300);
  EXPECT_NEAR(r.ate_rmse_m, std::sqrt(sum / 301), 1e-12);
  EXPECT_NEAR(r.ate_max_m, 0.3, 1e-12);
}

TEST(Metrics, RpePercentOfAScaledStraightLine) {
  // Straight 10 m line in steps of 1/16 m (exact in binary); the estimate
  // travels 10 % further for every metre: every segment has a 10 %
  // translation error and no rotation error.
  Trajectory gt, est;
  for (int k = 0; k <= 160; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.0625 * k, 0, 1);
    gt.stamps.push_back(k * 0.1);
    gt.poses.push_back(T);
    T.translation() = Eigen::Vector3d(1.1 * 0.0625 * k, 0, 1);
    est.stamps.push_back(k * 0.1);
    est.poses.push_back(T);
  }
  EvalOptions none;
  none.alignment = Alignment::none;
  const EvalResult r = evaluate(gt, est, none);
  ASSERT_EQ(r.rpe.size(), 5u);
  for (const auto& seg : r.rpe) {
    EXPECT_NEAR(seg.trans_mean_percent, 10.0, 1e-9) << seg.length_m;
    EXPECT_NEAR(seg.rot_mean_deg, 0.0, 1e-9);
  }
  EXPECT_NEAR(r.rpe[0].length_m, 1.0, 1e-12);
  EXPECT_NEAR(r.rpe[0].trans_rmse_m, 0.1, 1e-9);
  EXPECT_EQ(r.rpe[0].count, 145u);  // start poses with a full 1 m (16 steps) ahead
}

TEST(Association, MatchesWithinToleranceOnce) {
  const Trajectory gt = wavy_flight(100);
  Trajectory est = gt;
  for (auto& t : est.stamps) t += 0.004;  // 4 ms late
  EXPECT_EQ(associate(gt, est, 0.005).size(), 100u);
  EXPECT_EQ(associate(gt, est, 0.003).size(), 0u);
  EXPECT_EQ(associate(gt, est, 0.003, -0.004).size(), 100u);
  // Every ground-truth pose is used at most once even with a dense estimate.
  Trajectory dense;
  for (int k = 0; k < 300; ++k) {
    dense.stamps.push_back(gt.stamps.front() + k / 90.0);
    dense.poses.push_back(Eigen::Isometry3d::Identity());
  }
  const auto m = associate(gt, dense, 0.02);
  EXPECT_EQ(m.size(), 100u);
}

TEST(Metrics, TooFewMatchesIsAStatusNotACrash) {
  const Trajectory gt = wavy_flight(50, 0.0);
  const Trajectory late = wavy_flight(50, 1000.0);
  const EvalResult r = evaluate(gt, late, {});
  EXPECT_EQ(r.status, EvalStatus::too_few_matches);
  EXPECT_NE(r.message.find("matched"), std::string::npos);
  EvalOptions bad;
  bad.rpe_fractions = {0.5, 1.5};
  EXPECT_EQ(bad.validate(), "eval.rpe_fractions[1] = 1.5: must be in (0, 1]");
  EXPECT_THROW(evaluate(gt, gt, bad), Error);
  bad = {};
  bad.max_time_difference = std::nan("");
  EXPECT_EQ(bad.validate("options"), "options.max_time_difference = nan: must be >= 0");
}

}  // namespace
}  // namespace aploop::eval
