// The MPU-6050/9250 driver against the emulated chip: configuration written
// as the register map says, FIFO bursts scaled to SI units with stamps one
// sample period apart, overflow and stuck-FIFO resets, retries and
// re-initialisation after bus errors, self-test, and clear errors for a
// missing or wrong device.

#include "aploop/robot/mpu6050.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aploop/robot/fake_mpu6050.hpp"
#include "mpu6050_registers.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using testing::error_of;

// Emulated chip, bus and clock moving together.
struct Rig {
  explicit Rig(MpuModel model = MpuModel::kMpu6050, Mpu6050Options options = {})
      : chip(model), imu(bus, clock, options, [this](double s) { step(s); }) {
    bus.attach(0x68, chip);
  }
  void step(double dt) {
    clock.advance_by(dt);
    chip.advance(dt);
  }
  SimClock clock;
  FakeI2cBus bus;
  FakeMpu6050 chip;
  Mpu6050 imu;
};

TEST(Mpu6050, WakesAndConfiguresAsTheRegisterMapSays) {
  Rig rig;
  EXPECT_TRUE(rig.chip.asleep());  // power-on state
  rig.imu.initialise();
  EXPECT_FALSE(rig.chip.asleep());
  EXPECT_EQ(rig.chip.reg(mpu::kPwrMgmt1), 0x01);       // PLL with X gyro
  EXPECT_EQ(rig.chip.reg(mpu::kConfig), 3);            // DLPF 44/42 Hz
  EXPECT_EQ(rig.chip.reg(mpu::kSmplrtDiv), 4);         // 1 kHz / 5 = 200 Hz
  EXPECT_EQ(rig.chip.reg(mpu::kGyroConfig), 1 << 3);   // +-500 deg/s
  EXPECT_EQ(rig.chip.reg(mpu::kAccelConfig), 1 << 3);  // +-4 g
  EXPECT_EQ(rig.chip.reg(mpu::kFifoEn), 0xF8);         // temp, gyro xyz, accel
  EXPECT_EQ(rig.chip.reg(mpu::kUserCtrl), 0x40);       // FIFO on, reset bit cleared
  EXPECT_EQ(rig.imu.model(), MpuModel::kMpu6050);
  EXPECT_DOUBLE_EQ(rig.imu.rate_hz(), 200.0);
  EXPECT_EQ(rig.imu.describe(), "MPU-6050 at 0x68 on fake-i2c");
}

TEST(Mpu6050, ReadsTheFifoInSiUnitsWithStampsOnePeriodApart) {
  Rig rig;
  rig.imu.initialise();
  const Eigen::Vector3d gyro(0.1, -0.2, 0.3), accel(0.5, -1.0, 9.81);
  rig.chip.set_truth(gyro, accel, 31.0);
  rig.step(0.05);  // 10 samples at 200 Hz
  const auto r = rig.imu.read();
  ASSERT_EQ(r.size(), 10u);
  const double now = rig.clock.now();
  for (std::size_t i = 0; i < r.size(); ++i) {
    // Within one LSB: 1/65.5 deg/s and 1/8192 g.
    EXPECT_LT((r[i].gyro - gyro).cwiseAbs().maxCoeff(), std::numbers::pi / 180.0 / 65.5);
    EXPECT_LT((r[i].accel - accel).cwiseAbs().maxCoeff(), 9.80665 / 8192.0);
    EXPECT_NEAR(r[i].temperature_c, 31.0, 1.0 / 340.0);
    EXPECT_NEAR(r[i].t, now - 0.005 * (9 - double(i)), 1e-12);
  }
  EXPECT_TRUE(rig.imu.read().empty());  // nothing new
  // More than one burst (18 samples) at once.
  rig.step(0.2);
  EXPECT_EQ(rig.imu.read().size(), 40u);
  EXPECT_EQ(rig.imu.stats().samples, 50u);
}

TEST(Mpu6050, ResetsAnOverflowedFifoAndCarriesOn) {
  Rig rig;
  rig.imu.initialise();
  rig.step(1.0);  // 200 samples = 2800 bytes > 1024
  EXPECT_TRUE(rig.imu.read().empty());
  EXPECT_EQ(rig.imu.stats().fifo_overflows, 1u);
  EXPECT_EQ(rig.chip.fifo_bytes(), 0u);
  rig.step(0.02);
  EXPECT_EQ(rig.imu.read().size(), 4u);
}

TEST(Mpu6050, ResetsAStuckFifoAndGivesUpWhenItStaysStuck) {
  Rig rig;
  rig.imu.initialise();
  rig.step(0.02);
  rig.chip.stick_fifo_count(3);
  EXPECT_TRUE(rig.imu.read().empty());
  EXPECT_EQ(rig.imu.stats().fifo_stuck, 1u);
  rig.step(0.02);
  EXPECT_EQ(rig.imu.read().size(), 4u);  // the reset cured it

  rig.chip.stick_fifo_count(3, /*permanent=*/true);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(rig.imu.read().empty());  // max_fifo_resets = 5
  EXPECT_EQ(error_of([&] { rig.imu.read(); }),
            "MPU-6050 at 0x68 on fake-i2c: FIFO count off the sample boundary (stuck) 6 times "
            "in a row");
}

TEST(Mpu6050, ReportsAChipThatStopsSampling) {
  Rig rig;
  rig.imu.initialise();
  rig.chip.stop_sampling();
  std::string error;
  for (int i = 0; i < 100 && error.empty(); ++i) {
    rig.step(0.005);
    error = error_of([&] { rig.imu.read(); });
  }
  EXPECT_EQ(error,
            "MPU-6050 at 0x68 on fake-i2c: FIFO empty for too long (stopped) 6 times in a row");
}

TEST(Mpu6050, RetriesBusErrorsThenReinitialisesThenFails) {
  Rig rig;
  rig.imu.initialise();
  rig.step(0.02);
  rig.bus.fail_next(2, FakeI2cBus::Fault::kNack);
  EXPECT_EQ(rig.imu.read().size(), 4u);  // two retries were enough
  EXPECT_EQ(rig.imu.stats().bus_errors, 2u);
  EXPECT_EQ(rig.imu.stats().reinitialisations, 0u);

  // Four failures exhaust the three retries: the chip is configured again
  // (FIFO emptied) and the read goes on.
  rig.step(0.02);
  rig.bus.fail_next(4, FakeI2cBus::Fault::kShortRead);
  EXPECT_TRUE(rig.imu.read().empty());
  EXPECT_EQ(rig.imu.stats().reinitialisations, 1u);
  EXPECT_FALSE(rig.chip.asleep());
  rig.step(0.02);
  EXPECT_EQ(rig.imu.read().size(), 4u);

  rig.bus.fail_next(1000, FakeI2cBus::Fault::kNack);
  EXPECT_EQ(error_of([&] { rig.imu.read(); }), "fake-i2c: device 0x68: no acknowledge (NACK)");
}

TEST(Mpu6050, RefusesAMissingOrWrongDevice) {
  SimClock clock;
  FakeI2cBus bus;
  Mpu6050 imu(bus, clock, {}, [](double) {});
  EXPECT_EQ(error_of([&] { imu.initialise(); }), "fake-i2c: device 0x68: no acknowledge (NACK)");
  class Other final : public FakeRegisterDevice {
    std::uint8_t read_register(std::uint8_t) override { return 0x12; }
    void write_register(std::uint8_t, std::uint8_t) override {}
  } other;
  bus.attach(0x68, other);
  EXPECT_EQ(error_of([&] { imu.initialise(); }),
            "fake-i2c: device 0x68: WHO_AM_I = 0x12, not an MPU-6050 (0x68) or MPU-9250 (0x71)");
}

TEST(Mpu6050, SelfTestPassesAHealthyChipAndFailsAWeakOne) {
  Rig rig;
  rig.imu.initialise();
  rig.chip.set_truth(Eigen::Vector3d(0.01, 0.02, -0.01), Eigen::Vector3d(0, 0, 9.81));
  const MpuSelfTest ok = rig.imu.self_test();
  EXPECT_TRUE(ok.passed());
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(ok.accel_change[i]), 0.01) << i;
    EXPECT_LT(std::abs(ok.gyro_change[i]), 0.01) << i;
  }
  // The configuration is back after the test.
  EXPECT_EQ(rig.chip.reg(mpu::kGyroConfig), 1 << 3);
  EXPECT_EQ(rig.chip.reg(mpu::kAccelConfig), 1 << 3);
  rig.chip.set_self_test_gain(0.5);
  const MpuSelfTest weak = rig.imu.self_test();
  EXPECT_FALSE(weak.passed());
  EXPECT_NEAR(weak.gyro_change[0], -0.5, 0.01);
}

TEST(Mpu6050, RecognisesTheMpu9250) {
  Rig rig(MpuModel::kMpu9250);
  rig.imu.initialise();
  EXPECT_EQ(rig.imu.model(), MpuModel::kMpu9250);
  rig.chip.set_truth(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81), 40.0);
  rig.step(0.01);
  const auto r = rig.imu.read();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0].temperature_c, 40.0, 1.0 / 333.87);
  EXPECT_FALSE(rig.imu.self_test().supported);
}

TEST(Mpu6050, OptionsNameTheBrokenField) {
  Mpu6050Options o;
  EXPECT_EQ(o.validate(), "");
  o.gyro_range_dps = 300;
  EXPECT_EQ(o.validate(), "mpu6050.gyro_range_dps = 300: must be 250, 500, 1000 or 2000");
  o = {};
  o.dlpf = 7;
  EXPECT_EQ(o.validate(), "mpu6050.dlpf = 7: must be in [0, 6]");
}

}  // namespace
}  // namespace aploop::robot
