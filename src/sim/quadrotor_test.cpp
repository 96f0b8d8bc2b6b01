// The quadrotor model: hover equilibrium at the thrust that balances
// gravity, free fall onto the floor, roll and yaw torques with the signs of
// the rotor layout, the motor lag's time constant, and the battery sag.

#include "aploop/sim/quadrotor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aploop::sim {
namespace {

// Throttle that makes each rotor carry a quarter of the weight at the
// current pack voltage (the inverse of the ESC model).
double hover_throttle(const Quadrotor& q) {
  const QuadrotorParams& P = q.params();
  const double w = std::sqrt(P.mass * kGravity / 4.0 / P.thrust_coefficient);
  return w / (P.max_rotor_speed * q.state().voltage / P.battery.full_voltage());
}

QuadrotorState airborne() {
  QuadrotorState s;
  s.p_world = Eigen::Vector3d(0, 0, 1);
  return s;
}

TEST(Quadrotor, HoversAtTheBalancingThrust) {
  QuadrotorParams P;
  P.battery.internal_resistance = 0.0;  // no sag: the equilibrium is exact
  P.battery.capacity_ah = 1e6;
  QuadrotorState s = airborne();
  s.rotor_speed.fill(std::sqrt(P.mass * kGravity / 4.0 / P.thrust_coefficient));
  Quadrotor q(P, s);
  for (int k = 0; k < 2000; ++k) {
    const double u = hover_throttle(q);
    q.step({u, u, u, u}, 0.001);
  }
  EXPECT_NEAR(q.state().p_world.z(), 1.0, 1e-3);
  EXPECT_LT(q.state().w_body.norm(), 1e-9);
  // Hovering, the IMU measures +g along body z.
  EXPECT_NEAR(q.specific_force_body().z(), kGravity, 1e-6);
}

TEST(Quadrotor, FallsFreelyAndStopsOnTheFloor) {
  Quadrotor q(QuadrotorParams{}, airborne());
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // integrated from a_world (the IMU's)
  for (int k = 0; k < 200; ++k) {
    q.step({0, 0, 0, 0}, 0.001);
    v += q.state().a_world * 0.001;
  }
  // 0.2 s of fall with a little drag: just under g t^2 / 2 = 0.196 m.
  EXPECT_NEAR(q.state().p_world.z(), 1.0 - 0.5 * kGravity * 0.04, 0.01);
  for (int k = 0; k < 2000; ++k) {
    q.step({0, 0, 0, 0}, 0.001);
    v += q.state().a_world * 0.001;
  }
  EXPECT_EQ(q.state().p_world.z(), 0.0);
  EXPECT_EQ(q.state().v_world.norm(), 0.0);
  // The floor's stop is in the acceleration the IMU reads: integrated, it
  // comes to rest with the robot (it kept the impact speed, 4.4 m/s).
  EXPECT_LT(v.norm(), 1e-9);
}

TEST(Quadrotor, TorquesFollowTheRotorLayout) {
  // More thrust on the left rotors (0 front-left, 3 rear-left) lifts the
  // left side: a positive rotation about x (forward), body y (left) to z.
  Quadrotor roll(QuadrotorParams{}, airborne());
  for (int k = 0; k < 50; ++k) roll.step({0.6, 0.5, 0.5, 0.6}, 0.001);
  EXPECT_GT(roll.state().w_body.x(), 0.1);
  EXPECT_NEAR(roll.state().w_body.y(), 0.0, 1e-9);
  // More speed on the CCW rotors (0, 2) turns the body CW: negative yaw.
  Quadrotor yaw(QuadrotorParams{}, airborne());
  for (int k = 0; k < 50; ++k) yaw.step({0.6, 0.5, 0.6, 0.5}, 0.001);
  EXPECT_LT(yaw.state().w_body.z(), -0.01);
  EXPECT_NEAR(yaw.state().w_body.x(), 0.0, 1e-9);
}

TEST(Quadrotor, MotorsLagByTheirTimeConstant) {
  QuadrotorParams P;
  P.battery.internal_resistance = 0.0;
  Quadrotor q(P, airborne());
  const double target = 0.5 * P.max_rotor_speed;
  for (int k = 0; k < 30; ++k) q.step({0.5, 0.5, 0.5, 0.5}, 0.001);  // one time constant
  EXPECT_NEAR(q.state().rotor_speed[0] / target, 1.0 - std::exp(-1.0), 0.01);
}

TEST(Quadrotor, TheBatterySagsUnderLoad) {
  Quadrotor q(QuadrotorParams{}, airborne());
  const double rest = q.state().voltage;
  for (int k = 0; k < 200; ++k) q.step({0.8, 0.8, 0.8, 0.8}, 0.001);
  EXPECT_GT(q.state().current, 5.0);
  EXPECT_LT(q.state().voltage, rest - 0.1);
  EXPECT_LT(q.state().charge, 1.0);
  QuadrotorParams bad;
  bad.battery.cells = 0;
  EXPECT_EQ(bad.validate(), "quadrotor.battery.cells = 0: must be in [1, 14]");
}

}  // namespace
}  // namespace aploop::sim
