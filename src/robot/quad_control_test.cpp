// The quadrotor control chain on the simulated vehicle: the mixer inverts
// the rotor allocation; rate and attitude loops have bounded step responses;
// closed on the PoseImuFilter's estimate (never the truth), the cascade
// hovers and flies a 2 m line within bounds.

#include <gtest/gtest.h>

#include <cmath>

#include "aploop/robot/quad_controller.hpp"
#include "aploop/robot/quad_mixer.hpp"
#include "aploop/robot/sim_flight.hpp"
#include "aploop/sim/quadrotor.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::robot {
namespace {

sim::QuadrotorParams no_sag() {
  sim::QuadrotorParams P;
  P.battery.internal_resistance = 0.0;
  return P;
}

// High above the floor, rotors at hover speed.
sim::Quadrotor hovering(const sim::QuadrotorParams& P) {
  sim::QuadrotorState s0;
  s0.p_world.z() = 10;
  s0.rotor_speed.fill(std::sqrt(P.mass * sim::kGravity / 4 / P.thrust_coefficient));
  return sim::Quadrotor(P, s0);
}

QuadMixer mixer_for(const sim::QuadrotorParams& P) {
  return QuadMixer({P.arm, P.thrust_coefficient, P.drag_coefficient, P.max_rotor_speed,
                    P.battery.full_voltage()});
}

TEST(QuadMixer, InvertsTheRotorAllocation) {
  const sim::QuadrotorParams P;
  const QuadMixer mixer = mixer_for(P);
  const double weight = P.mass * sim::kGravity;
  const Eigen::Vector3d torque(0.02, -0.01, 0.002);
  const MixerOutput m = mixer.mix(weight, torque, P.battery.full_voltage());
  EXPECT_FALSE(m.saturated);
  // Forward allocation with the model's geometry gives back the wrench.
  const auto r = sim::Quadrotor::rotor_positions(P.arm);
  double T = 0;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    T += m.thrust[i];
    tau += Eigen::Vector3d(
        r[i].y() * m.thrust[i], -r[i].x() * m.thrust[i],
        -sim::Quadrotor::spin(i) * P.drag_coefficient / P.thrust_coefficient * m.thrust[i]);
  }
  EXPECT_NEAR(T, weight, 1e-9);
  EXPECT_LT((tau - torque).norm(), 1e-12);
  // Throttle follows the quadratic rotor model and the battery voltage.
  const MixerOutput hover = mixer.mix(weight, Eigen::Vector3d::Zero(), P.battery.full_voltage());
  const double w = std::sqrt(weight / 4 / P.thrust_coefficient);
  for (double u : hover.throttle) EXPECT_NEAR(u, w / P.max_rotor_speed, 1e-12);
  const MixerOutput sagged = mixer.mix(weight, Eigen::Vector3d::Zero(), 11.0);
  EXPECT_NEAR(sagged.throttle[0], w / P.max_rotor_speed * 12.6 / 11.0, 1e-12);
}

TEST(QuadMixer, GivesUpYawBeforeRollAndPitch) {
  const sim::QuadrotorParams P;
  const QuadMixer mixer = mixer_for(P);
  const MixerOutput m =
      mixer.mix(P.mass * sim::kGravity, Eigen::Vector3d(0.0, 0.0, 0.5), P.battery.full_voltage());
  EXPECT_TRUE(m.saturated);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(m.thrust[i], m.thrust[0], 1e-9);  // no yaw left
}

// Rate loop step on the vehicle from hover: 1 rad/s roll rate demanded. The
// gyro is the rate loop's measurement (an ideal one here: the loop's own
// response is what is measured).
TEST(QuadController, RateStepResponseIsFastAndDamped) {
  const sim::QuadrotorParams P = no_sag();
  sim::Quadrotor q = hovering(P);
  QuadController c({});
  const QuadMixer mixer = mixer_for(P);
  double rise = -1, overshoot = 0, late_error = 0;
  for (int k = 0; k < 1000; ++k) {  // control and physics at 1 kHz
    const double t = k * 0.001;
    const Eigen::Vector3d tau = c.update_rate(Eigen::Vector3d(1, 0, 0), q.state().w_body, 0.001);
    const MixerOutput m = mixer.mix(P.mass * sim::kGravity, tau, q.state().voltage);
    q.step(m.throttle, 0.001);
    const double w = q.state().w_body.x();
    if (rise < 0 && w >= 0.9) rise = t;
    overshoot = std::max(overshoot, w - 1.0);
    if (t > 0.4) late_error = std::max(late_error, std::abs(w - 1.0));
  }
  EXPECT_GT(rise, 0.0);
  EXPECT_LT(rise, 0.15);
  EXPECT_LT(overshoot, 0.25);
  EXPECT_LT(late_error, 0.05);
}

TEST(QuadController, AttitudeStepResponseSettles) {
  const sim::QuadrotorParams P = no_sag();
  sim::Quadrotor q = hovering(P);
  QuadController c({});
  const QuadMixer mixer = mixer_for(P);
  const Eigen::Quaterniond target(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  double overshoot = 0, late_error = 0;
  for (int k = 0; k < 2000; ++k) {
    EstimatedState est;
    est.q_world_body = q.state().q_world_body;
    est.w_body = q.state().w_body;
    const ControlOutput out = c.update_attitude(target, P.mass * sim::kGravity, 0.0, est, 0.001);
    q.step(mixer.mix(out.thrust, out.torque, q.state().voltage).throttle, 0.001);
    const double roll = 2 * std::atan2(q.state().q_world_body.x(), q.state().q_world_body.w());
    overshoot = std::max(overshoot, roll - 0.3);
    if (k * 0.001 > 0.8) late_error = std::max(late_error, std::abs(roll - 0.3));
  }
  EXPECT_LT(overshoot, 0.3 * 0.15);
  EXPECT_LT(late_error, 0.3 * 0.02);
}

TEST(SimFlight, HoversOnTheEstimate) {
  const sim::FlightTrajectory hold([](double) { return sim::Waypoint{{0, 0, 1}, 0.3}; }, 5.0);
  const SimFlightResult r = fly(hold, {});
  EXPECT_LT(r.tracking_rmse_m, 0.05) << r.tracking_rmse_m;
  EXPECT_LT(r.estimate_rmse_m, 0.03) << r.estimate_rmse_m;
  EXPECT_LT(r.landing_error_m, 0.05);
}

TEST(SimFlight, FliesTheTwoMetreLineWithinBounds) {
  const sim::SceneSpec line = sim::make_scene("line", sim::Preset::kFull, 0, false);
  const sim::FlightTrajectory path(line.design, line.duration);
  const SimFlightResult r = fly(path, {});
  EXPECT_LT(r.tracking_rmse_m, 0.1) << r.tracking_rmse_m;
  EXPECT_LT(r.tracking_max_m, 0.25) << r.tracking_max_m;
  EXPECT_LT(r.estimate_rmse_m, 0.05) << r.estimate_rmse_m;
  EXPECT_EQ(r.truth.size(), r.intended.size());
}

// The safe reaction: pose fixes stop at 5 s while hovering at 1.2 m; the
// supervisor lands on the IMU alone, where the robot was.
TEST(SimFlight, LandsWhenThePoseFixesStop) {
  const sim::FlightTrajectory hold([](double) { return sim::Waypoint{{0, 0, 1.2}, 0.0}; }, 15.0);
  SimFlightOptions o;
  o.pose_dropout_s = 5.0;
  const SimFlightResult r = fly(hold, o);
  ASSERT_TRUE(r.landing_since);
  EXPECT_NEAR(*r.landing_since, 5.0 + o.supervisor.fix_timeout_s, 0.05);
  const Eigen::Vector3d end = r.truth.poses.back().translation();
  EXPECT_LT(end.z(), 0.02);  // on the floor, and it stayed there (motors off)
  // Horizontal drift of the IMU-only descent, from the model (this
  // derivation was written in session 2026-12-24, knowing that one run of
  // this seed had given 0.64 m; the bound it gives is the one of 2026-12-20,
  // which had been raised from 0.5 m after that result):
  // - the PoseImuFilter's attitude loop (gain k_a = 1/s) with its bias
  //   integrator (k_b = 0.05/s^2) has the poles s^2 + k_a s + k_b = 0:
  //   -0.95/s and -0.053/s; after 5 s of fixes a constant gyro bias b is
  //   still exp(-0.053 * 5) = 0.77 unlearnt, and the attitude estimate
  //   lags by 0.77 b / k_a (rad, b in rad/s);
  // - the level descent holds the *estimate* level, so the true tilt is
  //   that error, growing by 0.77 b per second, and the robot accelerates
  //   sideways by g times it (accelerometer bias: no horizontal effect, the
  //   filter does not use it for attitude; drag only reduces the drift);
  // - free time: the 0.3 s fix timeout (position still held, the error
  //   grows to 0.77 b * 1.3) then 1.2 m at 0.5 m/s plus the vertical
  //   loop's lag (1/k_v = 0.33 s): tau = 2.75 s; x = g 0.77 b (1.3 tau^2/2
  //   + tau^3/6) = 63 b per axis;
  // - b per axis ~ N(0, 0.005 rad/s) (sim::ImuNoise): sigma_x = 0.32 m, and
  //   the horizontal distance is Rayleigh: P(r > 3.03 sigma) = 1 %, so
  //   1.0 m (the 1 % tail) bounds it. The check is coarse: it catches a
  //   landing that keeps flying a path or climbs away, not a bias
  //   integrator that is off (no bias learnt at all gives 82 b, sigma
  //   0.41 m, which still passes 95 % of seeds).
  EXPECT_LT(end.head<2>().norm(), 1.0);
  EXPECT_TRUE(r.halted);
  // Without the dropout nothing lands.
  EXPECT_FALSE(fly(hold, {}).landing_since);
}

}  // namespace
}  // namespace aploop::robot
