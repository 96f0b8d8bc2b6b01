#include "aploop/robot/fake_mpu6050.hpp"

#include <algorithm>
#include <cmath>

#include "mpu6050_registers.hpp"

namespace aploop::robot {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::int16_t saturate(double lsb) {
  return static_cast<std::int16_t>(std::clamp(std::round(lsb), -32768.0, 32767.0));
}

void put16(std::uint8_t* p, std::int16_t v) {
  p[0] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8);
  p[1] = static_cast<std::uint8_t>(v & 0xFF);
}

}  // namespace

FakeMpu6050::FakeMpu6050(MpuModel model) : model_(model) { power_on_reset(); }

void FakeMpu6050::power_on_reset() {
  regs_.fill(0);
  regs_[mpu::kPwrMgmt1] = mpu::kPwrSleep;  // RM 4.28: reset value 0x40, asleep
  regs_[mpu::kWhoAmI] = model_ == MpuModel::kMpu9250 ? mpu::kWhoAmI9250 : mpu::kWhoAmI6050;
  // Factory trim codes of a typical part (XA/YA/ZA_TEST = 0b10110, gyro 0b01110).
  for (std::uint8_t r : {mpu::kSelfTestX, mpu::kSelfTestY, mpu::kSelfTestZ})
    regs_[r] = (0b101 << 5) | 0b01110;
  regs_[mpu::kSelfTestA] = 0b00101010;
  fifo_.clear();
  phase_ = 0.0;
  ++resets_;
}

void FakeMpu6050::set_truth(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                            double temperature_c) {
  gyro_ = gyro;
  accel_ = accel;
  temperature_c_ = temperature_c;
}

bool FakeMpu6050::asleep() const { return (regs_[mpu::kPwrMgmt1] & mpu::kPwrSleep) != 0; }

double FakeMpu6050::rate_hz() const {
  const int dlpf = regs_[mpu::kConfig] & 7;
  const double gyro_rate = (dlpf == 0 || dlpf == 7) ? 8000.0 : 1000.0;
  return gyro_rate / (1 + regs_[mpu::kSmplrtDiv]);
}

std::array<double, 6> FakeMpu6050::self_test_response() const {
  // The response the factory trim predicts (RM 4.1 formulas), times a gain
  // that the tests use to emulate a damaged part.
  std::array<double, 6> r{};
  for (int i = 0; i < 3; ++i) {
    const int a_test = ((regs_[mpu::kSelfTestX + i] >> 3) & 0x1C) |
                       ((regs_[mpu::kSelfTestA] >> (4 - 2 * i)) & 0x03);
    const int g_test = regs_[mpu::kSelfTestX + i] & 0x1F;
    const bool a_on = (regs_[mpu::kAccelConfig] >> (7 - i)) & 1;
    const bool g_on = (regs_[mpu::kGyroConfig] >> (7 - i)) & 1;
    if (a_on) r[i] = self_test_gain_ * 4096.0 * 0.34 * std::pow(0.92 / 0.34, (a_test - 1) / 30.0);
    if (g_on)
      r[3 + i] =
          self_test_gain_ * (i == 1 ? -1.0 : 1.0) * 25.0 * 131.0 * std::pow(1.046, g_test - 1);
  }
  return r;
}

std::array<std::uint8_t, 14> FakeMpu6050::sample_bytes() const {
  const double accel_lsb = 16384.0 / (1 << ((regs_[mpu::kAccelConfig] >> 3) & 3));
  const double gyro_lsb = 131.0 / (1 << ((regs_[mpu::kGyroConfig] >> 3) & 3));
  const auto st = self_test_response();
  std::array<std::uint8_t, 14> b{};
  for (int i = 0; i < 3; ++i) {
    put16(&b[2 * i], saturate(accel_[i] / mpu::kStandardGravity * accel_lsb + st[i]));
    put16(&b[8 + 2 * i], saturate(gyro_[i] * kRadToDeg * gyro_lsb + st[3 + i]));
  }
  const double t_lsb = model_ == MpuModel::kMpu9250 ? (temperature_c_ - 21.0) * 333.87
                                                    : (temperature_c_ - 36.53) * 340.0;
  put16(&b[6], saturate(t_lsb));
  return b;
}

void FakeMpu6050::advance(double seconds) {
  if (asleep() || stopped_) return;
  const bool fifo_on = (regs_[mpu::kUserCtrl] & mpu::kUserCtrlFifoEn) != 0;
  const std::uint8_t en = regs_[mpu::kFifoEn];
  const double period = 1.0 / rate_hz();
  const std::size_t capacity =
      model_ == MpuModel::kMpu9250 ? mpu::kFifoBytes9250 : mpu::kFifoBytes6050;
  phase_ += seconds;
  // 1 ns of slack: steps of 5 ms must add up to whole samples despite
  // binary rounding (0.2 s is 39.999... periods of 0.005 s in doubles).
  while (phase_ >= period - 1e-9) {
    phase_ -= period;
    if (!fifo_on) continue;
    const auto b = sample_bytes();
    // Register order 59..72, each block only when enabled (RM 4.7).
    std::vector<std::uint8_t> s;
    if (en & mpu::kFifoEnAccel) s.insert(s.end(), b.begin(), b.begin() + 6);
    if (en & mpu::kFifoEnTemp) s.insert(s.end(), b.begin() + 6, b.begin() + 8);
    if (en & mpu::kFifoEnGyro) s.insert(s.end(), b.begin() + 8, b.end());
    for (std::uint8_t byte : s) {
      if (fifo_.size() >= capacity) {
        // Full: the oldest byte is lost and FIFO_OFLOW_INT is set.
        fifo_.pop_front();
        regs_[mpu::kIntStatus] |= mpu::kIntFifoOverflow;
      }
      fifo_.push_back(byte);
    }
  }
}

bool FakeMpu6050::auto_increment(std::uint8_t reg) const { return reg != mpu::kFifoRw; }

std::uint8_t FakeMpu6050::read_register(std::uint8_t reg) {
  const int count = stuck_count_ >= 0 ? stuck_count_ : static_cast<int>(fifo_.size());
  switch (reg) {
    case mpu::kIntStatus: {
      const std::uint8_t v = regs_[reg];
      regs_[reg] = 0;  // cleared by the read (RM 4.16)
      return v;
    }
    case mpu::kFifoCountH:
      // The low byte is latched with the high byte, so a burst of both is coherent.
      count_low_latch_ = static_cast<std::uint8_t>(count & 0xFF);
      return static_cast<std::uint8_t>(count >> 8);
    case mpu::kFifoCountH + 1:
      return count_low_latch_;
    case mpu::kFifoRw: {
      if (fifo_.empty() || stuck_count_ >= 0) return 0;
      const std::uint8_t v = fifo_.front();
      fifo_.pop_front();
      return v;
    }
    default:
      break;
  }
  if (reg >= mpu::kAccelXoutH && reg < mpu::kAccelXoutH + 14) {
    if (asleep()) return 0;
    return sample_bytes()[reg - mpu::kAccelXoutH];
  }
  return regs_[reg];
}

void FakeMpu6050::write_register(std::uint8_t reg, std::uint8_t value) {
  if (reg == mpu::kWhoAmI || reg == mpu::kIntStatus) return;  // read-only
  if (reg == mpu::kPwrMgmt1 && (value & mpu::kPwrDeviceReset)) {
    power_on_reset();
    return;
  }
  if (reg == mpu::kUserCtrl && (value & mpu::kUserCtrlFifoReset)) {
    fifo_.clear();
    if (!stuck_permanent_) stuck_count_ = -1;
    value &= static_cast<std::uint8_t>(~mpu::kUserCtrlFifoReset);  // self-clearing
  }
  regs_[reg] = value;
}

}  // namespace aploop::robot
