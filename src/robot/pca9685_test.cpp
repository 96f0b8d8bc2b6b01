// The PCA9685 driver against the emulated chip: prescaler per data sheet
// eq. 1 across 50..400 Hz, microsecond pulses at the real frequency, all-off
// as the safe state, the sleep/restart sequence and clear errors.

#include "aploop/robot/pca9685.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "aploop/robot/fake_pca9685.hpp"
#include "aploop/robot/motors.hpp"
#include "pca9685_registers.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using testing::error_of;

struct PwmRig {
  explicit PwmRig(Pca9685Options options = {})
      : pwm(bus, options, [this](double s) { chip.advance(s); }) {
    bus.attach(0x40, chip);
  }
  FakeI2cBus bus;
  FakePca9685 chip;
  Pca9685 pwm;
};

TEST(Pca9685, PrescaleFollowsTheDataSheetFormula) {
  // Eq. 1: round(25 MHz / (4096 f)) - 1; 200 Hz gives the reset value 0x1E.
  EXPECT_EQ(Pca9685::prescale_for(200, 25e6), 0x1E);
  EXPECT_EQ(Pca9685::prescale_for(50, 25e6), 121);
  EXPECT_EQ(Pca9685::prescale_for(400, 25e6), 14);
  EXPECT_EQ(Pca9685::prescale_for(1526, 25e6), 3);
  EXPECT_EQ(Pca9685::prescale_for(5000, 25e6), 3);  // the hardware minimum
}

TEST(Pca9685, InitialisesAsleepThenWakesWithEveryChannelOff) {
  for (double f : {50.0, 100.0, 200.0, 400.0}) {
    PwmRig rig(Pca9685Options{0x40, f, 25e6});
    EXPECT_TRUE(rig.chip.asleep());
    rig.pwm.initialise();
    EXPECT_FALSE(rig.chip.asleep());
    EXPECT_EQ(rig.chip.reg(pca::kPreScale), Pca9685::prescale_for(f, 25e6));
    EXPECT_NEAR(rig.chip.frequency_hz(), f, 0.02 * f) << f;  // prescaler rounding
    EXPECT_DOUBLE_EQ(rig.chip.frequency_hz(), rig.pwm.frequency_hz());
    for (int c = 0; c < 16; ++c) EXPECT_EQ(rig.chip.pulse_us(c), 0.0);
  }
}

TEST(Pca9685, PulsesInMicrosecondsAtTheRealFrequency) {
  PwmRig rig(Pca9685Options{0x40, 400.0, 25e6});
  rig.pwm.initialise();
  const double count_us = 1e6 / rig.pwm.frequency_hz() / 4096;  // ~0.6 us
  for (double us : {1000.0, 1500.0, 2000.0}) {
    rig.pwm.set_pulse_us(3, us);
    EXPECT_NEAR(rig.chip.pulse_us(3), us, count_us / 2 + 1e-9) << us;
  }
  rig.pwm.set_counts(5, 100, 500);
  EXPECT_NEAR(rig.chip.pulse_us(5), 400 * count_us, 1e-9);
  rig.pwm.set_off(3);
  EXPECT_EQ(rig.chip.pulse_us(3), 0.0);
  rig.pwm.set_pulse_us(3, 1200);
  rig.pwm.all_off();
  EXPECT_EQ(rig.chip.pulse_us(3), 0.0);
  EXPECT_EQ(rig.chip.pulse_us(5), 0.0);
}

TEST(Pca9685, SleepAndRestartResumeThePwm) {
  PwmRig rig;
  rig.pwm.initialise();
  rig.pwm.set_pulse_us(0, 1500);
  rig.pwm.sleep();
  EXPECT_TRUE(rig.chip.asleep());
  EXPECT_EQ(rig.chip.pulse_us(0), 0.0);
  EXPECT_TRUE(rig.chip.reg(pca::kMode1) & pca::kMode1Restart);
  rig.pwm.restart();
  EXPECT_TRUE(rig.chip.restarted());  // the driver waited for the oscillator
  EXPECT_FALSE(rig.chip.reg(pca::kMode1) & pca::kMode1Restart);
  EXPECT_NEAR(rig.chip.pulse_us(0), 1500, 1.0);
}

TEST(Pca9685, RefusesBadChannelsPulsesAndAMissingChip) {
  PwmRig rig(Pca9685Options{0x40, 400.0, 25e6});
  rig.pwm.initialise();
  EXPECT_EQ(error_of([&] { rig.pwm.set_pulse_us(16, 1000); }),
            "PCA9685 at 0x40 on fake-i2c: channel 16: must be in [0, 15]");
  EXPECT_NE(error_of([&] { rig.pwm.set_pulse_us(0, 3000); }).find("pulse 3000 us: must be in (0, "),
            std::string::npos);
  EXPECT_NE(error_of([&] { rig.pwm.set_pulse_us(0, std::numeric_limits<double>::quiet_NaN()); }),
            "");
  FakeI2cBus empty;
  Pca9685 missing(empty, {}, [](double) {});
  EXPECT_EQ(error_of([&] { missing.initialise(); }),
            "fake-i2c: device 0x40: no acknowledge (NACK)");
  const Pca9685Options slow{0x40, 10.0, 25e6};
  EXPECT_EQ(slow.validate(), "pca9685.frequency_hz = 10: must be in [24, 1526]");
}

}  // namespace
}  // namespace aploop::robot

namespace aploop::robot {
namespace {

TEST(EscMotors, MapsThrottleToPulsesAndStopsAtTheMinimum) {
  PwmRig rig(Pca9685Options{0x40, 400.0, 25e6});
  rig.pwm.initialise();
  EscMotors motors(rig.pwm, EscOptions{{0, 1, 2, 3}, 1000, 2000});
  const std::vector<double> throttle{0.0, 0.25, 0.5, 1.0};
  motors.command(throttle);
  const double count_us = 1e6 / rig.pwm.frequency_hz() / 4096;
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(rig.chip.pulse_us(i), 1000 + 1000 * throttle[i], count_us);
  motors.stop();
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rig.chip.pulse_us(i), 1000, count_us);
  const std::vector<double> bad{0.1, std::numeric_limits<double>::quiet_NaN(), 0.1, 0.1};
  EXPECT_EQ(error_of([&] { motors.command(bad); }),
            "4 ESCs on PCA9685 at 0x40 on fake-i2c: motor 1 command nan: must be in [0, 1]");
  EXPECT_NE(error_of([&] { motors.command(std::vector<double>{0.1}); }), "");
  EXPECT_EQ((EscOptions{{0, 0}, 1000, 2000}.validate()), "esc.channels = 0: must be distinct");
}

TEST(EscMotors, ReversibleEscsStopAtTheMiddlePulse) {
  PwmRig rig(Pca9685Options{0x40, 50.0, 25e6});
  rig.pwm.initialise();
  EscOptions o{{0, 1}, 1000, 2000};
  o.reversible = true;
  EscMotors wheels(rig.pwm, o);
  wheels.command(std::vector<double>{1.0, 0.0});
  wheels.stop();
  const double count_us = 1e6 / rig.pwm.frequency_hz() / 4096;
  EXPECT_NEAR(rig.chip.pulse_us(0), 1500, count_us);
  EXPECT_NEAR(rig.chip.pulse_us(1), 1500, count_us);
}

TEST(EscMotors, StopFallsBackToAllOffWhenThePulsesCannotBeWritten) {
  PwmRig rig;
  rig.pwm.initialise();
  EscMotors motors(rig.pwm, EscOptions{{0, 1}, 1000, 2000});
  motors.command(std::vector<double>{0.5, 0.5});
  rig.bus.fail_next(1, FakeI2cBus::Fault::kNack);  // the first pulse write fails
  motors.stop();
  EXPECT_EQ(rig.chip.pulse_us(0), 0.0);
  EXPECT_EQ(rig.chip.pulse_us(1), 0.0);
}

}  // namespace
}  // namespace aploop::robot
