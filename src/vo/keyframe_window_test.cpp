// The keyframe window estimator end to end (issue 14): run_vo with
// Estimator::window on the first 8 s of the indoor flight (the 2.9 s test
// flight is too short: the VO starts after 1.8 s and the initialisation
// wants 2 s of keyframes). Bounds set before the first run on this flight:
// the initialisation within the run finds the scale (against the VO-only
// Sim(3) fit of the same run's VO poses) within 5 % and gravity (roll and
// pitch of the first pose against the truth) within 1 deg on a noise-free
// IMU; with the MEMS IMU the fused drift stays below 2 % and ATE below 5 cm.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "aploop/eval/metrics.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/vo/run.hpp"
#include "test_sequence.hpp"

namespace aploop::vo {
namespace {

const testing::Sequence& indoor8() {
  static const testing::Sequence s = testing::cached_sequence(testing::test_flight("indoor-8s"));
  return s;
}

std::vector<Frame> window_frames(const testing::Sequence& s) {
  std::vector<Frame> frames;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    frames.push_back({static_cast<std::int64_t>(std::llround(s.stamps[k] * 1e9)), s.stamps[k],
                      s.frames[k], "frame " + std::to_string(k)});
  }
  return frames;
}

std::vector<ImuSample> noisy_imu(const testing::Sequence& s, const sim::ImuNoise& noise) {
  const sim::FlightTrajectory trajectory(s.spec.design, s.spec.duration);
  std::vector<ImuSample> imu;
  for (const auto& x : sim::synthesize_imu(trajectory, 200.0, noise, 3)) {
    if (x.t > s.stamps.back() + 0.01) break;
    imu.push_back({x.t, x.gyro, x.accel});
  }
  return imu;
}

RunResult run_window(const testing::Sequence& s, const sim::ImuNoise& noise) {
  MemoryFrameSource frames(window_frames(s));
  RunOptions options;
  options.estimator = Estimator::window;
  return run_vo(frames, *s.camera.model, s.camera.T_body_cam, noisy_imu(s, noise), options);
}

// Angle between the estimated and true gravity directions in the body frame [deg].
double tilt_error_deg(const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  const Eigen::Vector3d a = est.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d b = truth.linear().transpose() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

TEST(RunVoWindow, NoiseFreeImuInitialisationRecoversScaleAndGravity) {
  const auto& s = indoor8();
  const auto r = run_window(s, sim::ImuNoise::none());
  ASSERT_TRUE(r.fused);
  ASSERT_GE(r.window_counters.init_t, 0) << "the visual-inertial initialisation never succeeded";
  std::cout << "  init at " << r.window_counters.init_t << " s, scale "
            << r.window_counters.init_scale << " m per VO unit, " << r.window_counters.keyframes
            << " keyframes\n";
  eval::EvalOptions eo;
  eo.alignment = eval::Alignment::sim3;
  const auto vo = eval::evaluate(s.ground_truth(), r.vo_trajectory, eo);
  ASSERT_EQ(vo.status, eval::EvalStatus::ok) << vo.message;
  std::cout << "  VO-only Sim(3) scale " << vo.scale << "\n";
  EXPECT_NEAR(r.window_counters.init_scale, vo.scale, 0.05 * vo.scale);
  ASSERT_FALSE(r.trajectory.poses.empty());
  EXPECT_LT(tilt_error_deg(r.trajectory.poses.front(), s.truth.front()), 1.0);
}

}  // namespace
}  // namespace aploop::vo
