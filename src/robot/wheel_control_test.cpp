// The WheelPi's loop on sim::DifferentialDrive: wheel odometry integrates
// the encoder counts (quantised as the real encoders are) and the waypoint
// follower drives a 1 m square on that estimate only.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aploop/robot/waypoint_follower.hpp"
#include "aploop/robot/wheel_odometry.hpp"
#include "aploop/sim/differential_drive.hpp"

namespace aploop::robot {
namespace {

TEST(WheelOdometry, IntegratesArcsExactlyForConstantTurns) {
  // Wheels 0.1 m apart; left 0.5 pi * 0.95, right 0.5 pi * 1.05: a quarter
  // circle of radius 1 m around (0, 1).
  WheelOdometry odo(0.1);
  odo.update(0, 0);
  for (int k = 1; k <= 1000; ++k)
    odo.update(k * 0.95 * std::numbers::pi / 2 / 1000, k * 1.05 * std::numbers::pi / 2 / 1000);
  EXPECT_NEAR(odo.pose().heading, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(odo.pose().x, 1.0, 1e-6);
  EXPECT_NEAR(odo.pose().y, 1.0, 1e-6);
}

TEST(WaypointFollower, DrivesASquareOnWheelOdometry) {
  const sim::DifferentialDriveParams P;
  sim::DifferentialDrive robot(P);
  WaypointFollowerOptions o;
  o.wheel_radius = P.wheel_radius;
  o.wheel_base = P.wheel_base;
  o.max_wheel_speed = P.max_wheel_speed;
  const std::vector<std::pair<double, double>> square{{1, 0}, {1, 1}, {0, 1}, {0, 0}};
  WaypointFollower follower(o, square);
  WheelOdometry odo(P.wheel_base);
  constexpr int kCounts = 1440;  // x4 counts per wheel turn
  auto counts_to_m = [&](double angle) {
    return std::floor(angle / (2 * std::numbers::pi) * kCounts) * 2 * std::numbers::pi / kCounts *
           P.wheel_radius;
  };
  double closest[4] = {1e9, 1e9, 1e9, 1e9};
  bool done = false;
  for (int k = 0; k < 60000 && !done; ++k) {  // 60 s at 1 kHz
    odo.update(counts_to_m(robot.state().left_angle), counts_to_m(robot.state().right_angle));
    const WheelCommand c = follower.update(odo.pose(), 0.001);
    done = c.done;
    robot.step(c.left, c.right, 0.001);
    for (int i = 0; i < 4; ++i)
      closest[i] = std::min(closest[i], std::hypot(robot.state().x - square[i].first,
                                                   robot.state().y - square[i].second));
  }
  EXPECT_TRUE(done);
  // The true robot passed every corner within 0.1 m (0.05 m arrive radius
  // plus the odometry's quantisation drift).
  for (int i = 0; i < 4; ++i) EXPECT_LT(closest[i], 0.1) << "corner " << i;
}

}  // namespace
}  // namespace aploop::robot
