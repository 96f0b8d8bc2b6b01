// Simulated devices: the IMU hands out sim's synthesised samples as the
// clock passes them (hover: gravity on z, no rotation), the battery sags
// under load and drains, the simulated motors keep the command and stop;
// the simulated quadrotor's IMU feels the floor stop a fall.

#include <gtest/gtest.h>

#include "aploop/robot/battery.hpp"
#include "aploop/robot/sim_imu.hpp"
#include "aploop/robot/sim_motors.hpp"
#include "aploop/robot/sim_vehicle.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

TEST(SimImu, ReleasesSamplesAsTheClockPasses) {
  const sim::FlightTrajectory hover([](double) { return sim::Waypoint{}; }, 2.0);
  SimClock clock;
  SimImu imu(hover, clock, 200.0, sim::ImuNoise::none(), 1);
  EXPECT_EQ(imu.read().size(), 1u);  // t = 0
  clock.advance_to(0.1);
  const auto r = imu.read();
  ASSERT_EQ(r.size(), 20u);  // 0.005 .. 0.1
  for (const auto& s : r) {
    EXPECT_NEAR(s.accel.z(), sim::kGravity, 1e-9);
    EXPECT_NEAR(s.gyro.norm(), 0.0, 1e-9);
  }
  EXPECT_TRUE(imu.read().empty());
}

TEST(SimBattery, SagsUnderLoadAndDrains) {
  SimBattery b(BatteryModel{3, 2.0, 4.2, 3.3, 0.05});
  EXPECT_NEAR(b.read().voltage_v, 12.6, 1e-9);
  b.draw(20.0, 36.0);  // 0.2 Ah of 2 Ah
  const BatteryReading r = b.read();
  EXPECT_NEAR(r.charge_fraction, 0.9, 1e-12);
  EXPECT_NEAR(r.voltage_v, 3 * (3.3 + 0.9 * 0.9) - 20.0 * 0.05, 1e-9);
  EXPECT_EQ((BatteryModel{3, 2.0, 3.0, 3.3, 0.05}.validate()),
            "battery.full_cell_v = 3: must be > empty_cell_v");
}

TEST(SimMotors, KeepTheCommandAndStop) {
  SimMotors m(4);
  m.command(std::vector<double>{0.1, 0.2, 0.3, 0.4});
  EXPECT_EQ(m.throttle()[3], 0.4);
  m.stop();
  EXPECT_EQ(m.throttle(), std::vector<double>(4, 0.0));
  EXPECT_THROW(m.command(std::vector<double>{0.1, 2.0, 0.3, 0.4}), Error);
}

TEST(SimQuadrotorImu, FeelsTheFloorStopAFall) {
  // Dropped from 0.3 m with the motors off, the robot meets the floor at
  // over 2 m/s and stands. Integrating its ideal IMU must bring the velocity
  // back to zero with it: the floor's push has to be in the readings. It was
  // not (the IMU saw only the free acceleration, and point samples), so the
  // FlyPi's EKF kept descending after touch-down while EVO saw the robot
  // stand, and gated every motion (issue 12, seeds 2 and 10).
  SimVehicleOptions o;
  o.imu_noise = sim::ImuNoise::none();
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = Eigen::Vector3d(0, 0, 0.3);
  auto vehicle = std::make_shared<SimVehicle>(o, start);
  const auto imu = vehicle->imu();
  vehicle->motors()->stop();
  vehicle->advance_to(0.0);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double t_prev = 0.0, fastest = 0.0;
  for (int k = 1; k <= 200; ++k) {
    vehicle->advance_to(0.005 * k);
    for (const ImuReading& r : imu->read()) {
      // Level all along (equal rotors, then the floor): body = world.
      v += (r.accel - Eigen::Vector3d(0, 0, sim::kGravity)) * (r.t - t_prev);
      t_prev = r.t;
      fastest = std::max(fastest, v.norm());
    }
  }
  EXPECT_NEAR(t_prev, 1.0, 1e-9);
  EXPECT_EQ(vehicle->true_pose().translation().z(), 0.0);
  EXPECT_GT(fastest, 2.0);
  EXPECT_LT(v.norm(), 1e-6);  // was the impact speed, over 2 m/s
}

}  // namespace
}  // namespace aploop::robot
