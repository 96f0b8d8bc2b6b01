// EvoEkf: the buffered replay fuses a late vision measurement exactly as an
// on-time one; the metric scale comes from the IMU; and the simulated FlyPi
// flies a short flight closed on EVO + EKF (rendered office, no pose fixes).

#include "aploop/robot/evo_ekf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "aploop/camera/catalog.hpp"
#include "aploop/robot/sim_flight.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::robot {
namespace {

double smooth(double x) {  // min-jerk 0 -> 1 on [0, 1]
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}

// At rest 0.5 s, up 1 m in 2 s, 1 m sideways in 2 s, hold.
sim::FlightTrajectory climb_and_move() {
  return sim::FlightTrajectory(
      [](double t) {
        const double up = smooth((t - 0.5) / 2.0), side = smooth((t - 2.5) / 2.0);
        return sim::Waypoint{{side, 0.3 * side, 0.1 + up}, 0.2};
      },
      5.5);
}

// EVO's results emulated from the truth: a segment starts at the first frame;
// the first motion (as after a two-view initialisation) comes once the body
// has moved 0.1 m from there, then one per frame; translations in VO units
// (metric / lambda).
std::vector<EvoMeasurement> emulated_evo(const sim::FlightTrajectory& f, double lambda) {
  std::vector<EvoMeasurement> out;
  const Eigen::Isometry3d T0 = f.state(0.0).T_world_body;
  Eigen::Isometry3d prev = T0;
  double prev_t = 0.0;
  bool tracking = false;
  for (int k = 0; k / 30.0 <= f.duration(); ++k) {
    const double t = k / 30.0;
    const Eigen::Isometry3d T = f.state(t).T_world_body;
    EvoMeasurement m;
    m.t = t;
    m.segment_start = k == 0;
    if (k > 0 && (tracking || (T.translation() - T0.translation()).norm() > 0.1)) {
      tracking = true;
      vo::VoMotion v;
      v.t_prev = prev_t;
      v.t = t;
      v.rotation = Eigen::Quaterniond(prev.linear().transpose() * T.linear());
      v.translation = prev.linear().transpose() * (T.translation() - prev.translation()) / lambda;
      v.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-8;
      m.motion = v;
      m.tracking = true;
    }
    if (k == 0 || m.motion) {
      prev = T;
      prev_t = t;
    }
    out.push_back(m);
  }
  return out;
}

// Runs the filter with each vision result handed over `latency` after its
// exposure (in IMU time).
EvoEkf run(const sim::FlightTrajectory& f, double lambda, double latency) {
  const std::vector<sim::ImuSample> imu = sim::synthesize_imu(f, 200.0, sim::ImuNoise::none(), 1);
  const std::vector<EvoMeasurement> evo = emulated_evo(f, lambda);
  EvoEkf ekf({}, f.position(0), f.yaw(0));
  std::size_t next = 0;
  for (const sim::ImuSample& s : imu) {
    ekf.add_imu({s.t, s.gyro, s.accel});
    while (next < evo.size() && evo[next].t + latency <= s.t) {
      EXPECT_FALSE(ekf.add_vision(evo[next]).has_value());
      ++next;
    }
  }
  // The frames still in flight when the IMU ends (their exposures are
  // within it).
  for (; next < evo.size(); ++next) EXPECT_FALSE(ekf.add_vision(evo[next]).has_value());
  return ekf;
}

TEST(EvoEkf, ALateMeasurementIsFusedAsIfOnTime) {
  const sim::FlightTrajectory f = climb_and_move();
  // Handed over within one IMU period of the exposure, and 80 ms (~2.4
  // frames) late: the delayed filter sees the same samples in the same
  // order, so the estimates agree to rounding.
  const EvoEkf on_time = run(f, 0.4, 0.0);
  const EvoEkf late = run(f, 0.4, 0.08);
  ASSERT_TRUE(on_time.ready());
  EXPECT_GT(on_time.counters().motions_fused, 100);
  EXPECT_EQ(late.counters().motions_fused, on_time.counters().motions_fused);
  EXPECT_GT(late.counters().replayed, on_time.counters().replayed);
  EXPECT_LT((late.state().p_world - on_time.state().p_world).norm(), 1e-9);
  EXPECT_LT((late.state().v_world - on_time.state().v_world).norm(), 1e-9);
  EXPECT_LT(late.state().q_world_body.angularDistance(on_time.state().q_world_body), 1e-9);
}

TEST(EvoEkf, TakesItsScaleFromTheImuAndStartsAtThePad) {
  const sim::FlightTrajectory f = climb_and_move();
  const EvoEkf ekf = run(f, 0.4, 0.05);
  // Noise-free IMU and exact VO motions: what is left is the integration
  // (midpoint at 200 Hz, samples held to the 30 Hz frame stamps, O(dt^2)
  // per step) and the first scale, the IMU's 0.1 m climb over the VO's
  // (the same integration). 1 % of lambda and 1 cm over the 1.4 m flight
  // are an order above that and far below a filter that lost the scale
  // (lambda stays at its prior 1.0: 150 % off) or the start pose. (This
  // test first expected 1 / lambda: the convention, not the bound, was
  // wrong.)
  EXPECT_NEAR(ekf.scale(), 0.4, 0.01 * 0.4);  // metric = lambda * VO
  const sim::FlightState end = f.state(f.duration());
  EXPECT_LT((ekf.state().p_world - end.T_world_body.translation()).norm(), 0.01);
  EXPECT_LT(ekf.state().q_world_body.angularDistance(Eigen::Quaterniond(end.T_world_body.linear())),
            0.01);
}

TEST(EvoEkf, StaleAndSkippedMeasurementsAreNotFused) {
  const sim::FlightTrajectory f = climb_and_move();
  EvoEkfOptions o;
  o.max_replay_s = 0.05;  // shorter than the latency below: everything is stale
  const std::vector<sim::ImuSample> imu = sim::synthesize_imu(f, 200.0, sim::ImuNoise::none(), 1);
  std::vector<EvoMeasurement> evo = emulated_evo(f, 0.4);
  EvoEkf ekf(o, f.position(0), f.yaw(0));
  std::size_t next = 0;
  for (const sim::ImuSample& s : imu) {
    ekf.add_imu({s.t, s.gyro, s.accel});
    // The first frame is handed over at once (the filter starts there).
    while (next < evo.size() && evo[next].t + (next == 0 ? 0.0 : 0.2) <= s.t)
      (void)ekf.add_vision(evo[next++]);
  }
  ASSERT_TRUE(ekf.ready());
  EXPECT_EQ(ekf.counters().motions_fused, 0);
  EXPECT_GT(ekf.counters().stale, 100);
}

// What both closed-loop EVO flights fly in: the office scene, its start pad
// and a cata480 camera rendering it (one thread, no supersampling).
struct OfficeEvoRig {
  static sim::RenderOptions render_options() {
    sim::RenderOptions ro;
    ro.supersampling = 1;
    ro.threads = 1;
    return ro;
  }
  SimFlightOptions options() const {
    SimFlightOptions o;
    o.renderer = &renderer;
    o.camera = &camera;
    o.pose_latency_s = 0.03;
    return o;
  }

  sim::SceneSpec office = sim::make_scene("office", sim::Preset::kFull, 1, true);
  sim::FlightTrajectory eight{office.design, office.duration};
  Eigen::Vector3d start = eight.position(0);
  double yaw = eight.yaw(0);
  camera::MountedCamera camera = camera::make_camera("cata480");
  sim::Renderer renderer{office.scene, camera, render_options()};
};

// A short flight closed on EVO + EKF in the office: take-off at the start
// of the figure-of-eight, 1 m out along its first leg and back, landing.
// The controller sees only the EvoEkf's estimate; EVO runs on frames
// rendered at the true pose at 30 Hz, each fused 30 ms after its exposure.
//
// Bound, derived before the first run (from measured parts, not from this
// flight):
// - the controller on a good estimate: the pose-fix flights land within
//   0.025-0.041 m (docs/robot.md, one-thread loop): <= 0.05 m;
// - the estimate's drift at the landing: EVO + EKF offline (bench/
//   vo_accuracy, docs/benchmarks.md) drifts 1.06-2.01 % of the path on the
//   line, 2.51-2.89 % on lift-off, 1.26-1.79 % on the office (3 seeds
//   each): at most 2.9 % of this 4.3 m flight (1.15 m up, 2 m out and back,
//   1.15 m down) = 0.125 m; doubled because three seeds do not bound the
//   spread and the closed loop renders other images: 0.25 m;
// so the true landing is within 0.25 + 0.05 = 0.3 m of the start (the
// issue's landing goal) and the estimate within 0.25 m of the truth there.
// EVO must not be lost (0 losses in 54 offline runs): the supervisor never
// lands early, and the EKF refuses no motion for another reason than its
// gate.
TEST(SimFlight, FliesAShortFlightOnEvoAndLandsAtItsStart) {
  const OfficeEvoRig rig;
  const Eigen::Vector3d start = rig.start;
  const double yaw = rig.yaw;
  const Eigen::Vector3d out = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);  // first leg
  const sim::FlightTrajectory path(
      [=](double t) {
        const double up = smooth((t - 0.5) / 3.0) - smooth((t - 9.5) / 3.0);
        const double side = smooth((t - 3.5) / 3.0) - smooth((t - 6.5) / 3.0);
        return sim::Waypoint{start + Eigen::Vector3d(0, 0, 1.15 * up) + out * side, yaw};
      },
      13.0);
  SimFlightOptions o = rig.options();
  const SimFlightResult r = fly(path, o);
  ASSERT_TRUE(r.evo);
  EXPECT_LT(r.landing_error_m, 0.3) << r.landing_error_m;
  EXPECT_LT(r.landing_estimate_error_m, 0.25) << r.landing_estimate_error_m;
  EXPECT_FALSE(r.landing_since) << *r.landing_since;
  EXPECT_GT(r.evo->motions_fused, 0);
  EXPECT_EQ(r.evo->motions_refused, 0);
  std::cout << "EVO flight: tracking RMSE " << r.tracking_rmse_m << " m, max " << r.tracking_max_m
            << " m, landing " << r.landing_error_m << " m, estimate at landing "
            << r.landing_estimate_error_m << " m, estimate RMSE " << r.estimate_rmse_m
            << " m, scale " << r.evo_scale << ", fused " << r.evo->motions_fused << ", gated "
            << r.evo->motions_gated << ", segments " << r.evo->segments << "\n";
}

// The safe reaction to losing EVO: frames stop 6 s into a hover at 1.2 m
// over the office start; the EKF's stamp stops advancing, the supervisor
// lands level on the IMU alone where the robot is and stops the motors.
// Asserted: when the landing starts (the last frame's exposure plus the
// supervisor's timeout, within one 30 Hz frame and a control period: the
// last frame before 6 s is up to 33 ms earlier, and it is fused 30 ms after
// its exposure) and that the robot ends on the floor with its motors off.
// No horizontal bound: the drift depends on the EKF's bias estimate after
// 6 s, which no model here predicts (the pose-fix filter's bound in
// quad_control_test.cpp does not carry over).
TEST(SimFlight, LandsWhenEvoIsLost) {
  const OfficeEvoRig rig;
  const Eigen::Vector3d start = rig.start;
  const double yaw = rig.yaw;
  const sim::FlightTrajectory hover(
      [=](double t) {
        return sim::Waypoint{start + Eigen::Vector3d(0, 0, 1.15 * smooth((t - 0.5) / 3.0)), yaw};
      },
      14.0);
  SimFlightOptions o = rig.options();
  o.pose_dropout_s = 6.0;
  const SimFlightResult r = fly(hover, o);
  ASSERT_TRUE(r.evo);
  ASSERT_TRUE(r.landing_since);
  const double expected = 6.0 + o.supervisor.fix_timeout_s;
  EXPECT_GT(*r.landing_since, expected - 1.0 / 30 - 0.005) << *r.landing_since;
  EXPECT_LT(*r.landing_since, expected + 0.005) << *r.landing_since;
  EXPECT_LT(r.truth.poses.back().translation().z(), 0.1);  // on the floor (skids at 0.05 m)
  EXPECT_TRUE(r.halted);
  std::cout << "EVO lost at 6 s: landing from " << *r.landing_since << " s, came down "
            << (r.truth.poses.back().translation() - start).head<2>().norm()
            << " m (horizontal) from the start\n";
}

}  // namespace
}  // namespace aploop::robot
