// run_vo end to end: VO + EKF on a short rendered flight with its IMU, and
// with IMU gaps and outliers (issue 4 robustness).
#include "aploop/vo/run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aploop/core/error.hpp"
#include "aploop/sim/imu.hpp"
#include "test_sequence.hpp"

namespace aploop::vo {
namespace {

using testing::indoor;

std::vector<Frame> frames_of(const testing::Sequence& s) {
  std::vector<Frame> frames;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    frames.push_back({static_cast<std::int64_t>(std::llround(s.stamps[k] * 1e9)), s.stamps[k],
                      s.frames[k], "frame " + std::to_string(k)});
  }
  return frames;
}

std::vector<ImuSample> imu_of(const testing::Sequence& s) {
  const sim::FlightTrajectory trajectory(s.spec.design, s.spec.duration);
  std::vector<ImuSample> imu;
  for (const auto& x : sim::synthesize_imu(trajectory, 200.0, {}, 3)) {
    if (x.t > s.stamps.back() + 0.01) break;
    imu.push_back({x.t, x.gyro, x.accel});
  }
  return imu;
}

eval::EvalResult evaluate_se3(const testing::Sequence& s, const RunResult& r) {
  eval::EvalOptions options;
  options.alignment = eval::Alignment::se3;
  return eval::evaluate(s.ground_truth(), r.trajectory, options);
}

void expect_finite(const RunResult& r) {
  for (const auto& pose : r.trajectory.poses) ASSERT_TRUE(pose.matrix().allFinite());
  for (const auto& p : r.cloud.points) ASSERT_TRUE(p.position.allFinite());
}

TEST(RunOptions, NestedOptionsAreValidatedUnderTheirOwner) {
  RunOptions o;
  EXPECT_EQ(o.validate(), "");
  o.ekf.gyro_noise_density = -1;
  EXPECT_EQ(o.validate(), "run.ekf.gyro_noise_density = -1: must be >= 0");
  o = {};
  o.odometry.tracker.max_iterations = 0;
  EXPECT_EQ(o.validate(), "run.odometry.tracker.max_iterations = 0: must be > 0");
  EXPECT_EQ(o.odometry.validate(), "odometry.tracker.max_iterations = 0: must be > 0");
  o = {};
  o.odometry.motion.sigma_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.validate(), "run.odometry.motion.sigma_px = nan: must be > 0");
  o = {};
  o.static_window_s = 0;
  EXPECT_EQ(o.validate(), "run.static_window_s = 0: must be > 0");
  // The first problem wins: the nested odometry set is checked before the run's own fields.
  o.odometry.window = 1;
  EXPECT_EQ(o.validate(), "run.odometry.window = 1: must be >= 2");
}

TEST(RunOptions, RunVoRefusesInvalidOptionsWithTheMessage) {
  RunOptions o;
  o.ekf.max_accel = -3;
  MemoryFrameSource none({});
  const auto cam = camera::make_camera("cata480");
  try {
    run_vo(none, *cam.model, cam.T_body_cam, {}, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "run.ekf.max_accel = -3: must be > 0");
  }
}

TEST(RunVo, FusedShortFlightIsMetricWithSmallDrift) {
  const auto& s = indoor();
  MemoryFrameSource frames(frames_of(s));
  const auto r = run_vo(frames, *s.camera.model, s.camera.T_body_cam, imu_of(s), {});
  ASSERT_TRUE(r.fused);
  expect_finite(r);
  EXPECT_EQ(r.trajectory.size(), s.frames.size());  // the EKF gives every frame a pose
  const auto e = evaluate_se3(s, r);
  ASSERT_EQ(e.status, eval::EvalStatus::ok) << e.message;
  std::cout << "  fused: ATE " << e.ate_rmse_m << " m, drift " << e.drift_percent << " %, scale "
            << r.final_scale << " m per VO unit\n";
  // Metric without any alignment scale: SE(3) only. (No drift bound here: in
  // 3 s the scale has not settled, measured 4.5 % drift; on the full
  // sequences fused beats VO-only, docs/benchmarks.md.)
  EXPECT_LT(e.ate_rmse_m, 0.03);
  // Within 10 % of the VO-only Sim(3) fit of this sequence (3.43 m per VO unit).
  EXPECT_NEAR(r.final_scale, 3.43, 0.34);
  EXPECT_GT(r.ekf_counters.vo_accepted, static_cast<long>(s.frames.size()) / 3);
  for (const std::string stage : {"features", "flow", "motion", "depth", "ekf", "total"}) {
    EXPECT_GT(r.timer.stats(stage).count, 0u) << stage;
  }
}

TEST(RunVo, ImuGapsAndOutliersNeverGiveNaN) {
  const auto& s = indoor();
  auto imu = imu_of(s);
  std::vector<ImuSample> damaged;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const double t = imu[i].t;
    if (t > 1.9 && t < 2.4) continue;  // a 0.5 s gap
    ImuSample x = imu[i];
    if (i % 50 == 7) x.accel.x() = std::numeric_limits<double>::quiet_NaN();
    if (i % 50 == 21) x.gyro.z() = 1e4;    // spike
    if (i % 50 == 33) x.accel.z() = -5e3;  // spike
    damaged.push_back(x);
  }
  MemoryFrameSource frames(frames_of(s));
  const auto r = run_vo(frames, *s.camera.model, s.camera.T_body_cam, damaged, {});
  expect_finite(r);
  EXPECT_GT(r.ekf_counters.imu_rejected(), 10);
  EXPECT_GE(r.ekf_counters.imu_gaps, 1);
  const auto e = evaluate_se3(s, r);
  ASSERT_EQ(e.status, eval::EvalStatus::ok);
  std::cout << "  damaged IMU: ATE " << e.ate_rmse_m << " m, drift " << e.drift_percent << " %\n";
  EXPECT_LT(e.ate_rmse_m, 0.1);
}

TEST(RunVo, WithoutImuTheOutputIsTheVoTrajectory) {
  const auto& s = indoor();
  MemoryFrameSource frames(frames_of(s));
  RunOptions options;
  options.use_imu = false;
  const auto r = run_vo(frames, *s.camera.model, s.camera.T_body_cam, imu_of(s), options);
  EXPECT_FALSE(r.fused);
  EXPECT_EQ(r.trajectory.size(), r.vo_trajectory.size());
  EXPECT_FALSE(r.cloud.points.empty());
  RunOptions bad;
  bad.initial_scale = -1;
  MemoryFrameSource again(frames_of(s));
  EXPECT_THROW(run_vo(again, *s.camera.model, s.camera.T_body_cam, {}, bad), Error);
}

}  // namespace
}  // namespace aploop::vo
