#include "aploop/robot/mpu6050.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <thread>

#include "aploop/core/log.hpp"
#include "aploop/core/validate.hpp"
#include "mpu6050_registers.hpp"

namespace aploop::robot {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Samples per burst transfer: 18 * 14 = 252 bytes keeps every transfer under
// the 255-byte limit of SMBus-style adapters and short on a 400 kHz bus.
constexpr int kBurstSamples = 18;

std::int16_t be16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] << 8 | p[1]));
}

// Full-scale code (FS_SEL / AFS_SEL, bits 4:3) of a range in {base, 2 base, 4 base, 8 base}.
int range_code(double range, double base) {
  for (int code = 0; code < 4; ++code)
    if (range == base * (1 << code)) return code;
  return -1;
}

}  // namespace

std::string Mpu6050Options::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(address == 0x68 || address == 0x69, "address", static_cast<int>(address),
          "0x68 or 0x69 (AD0 low or high)");
  v.in_range("dlpf", dlpf, 0, 6);
  v.in_range("sample_rate_divider", sample_rate_divider, 0, 255);
  v.check(range_code(gyro_range_dps, 250.0) >= 0, "gyro_range_dps", gyro_range_dps,
          "250, 500, 1000 or 2000");
  v.check(range_code(accel_range_g, 2.0) >= 0, "accel_range_g", accel_range_g, "2, 4, 8 or 16");
  v.in_range("max_retries", max_retries, 0, 100);
  v.in_range("max_fifo_resets", max_fifo_resets, 1, 1000);
  v.in_range("stuck_polls", stuck_polls, 1, 1000);
  return v.message();
}

bool MpuSelfTest::passed() const {
  if (!supported) return false;
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(accel_change[i]) <= 0.14 && std::abs(gyro_change[i]) <= 0.14)) return false;
  return true;
}

Mpu6050::Mpu6050(I2cBus& bus, const Clock& clock, Mpu6050Options options, Sleep sleep)
    : bus_(bus), clock_(clock), options_(options), sleep_(std::move(sleep)) {
  require_valid(options_.validate());
  if (!sleep_)
    sleep_ = [](double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); };
}

double Mpu6050::rate_hz() const {
  const double gyro_rate = (options_.dlpf == 0) ? 8000.0 : 1000.0;
  return gyro_rate / (1 + options_.sample_rate_divider);
}

std::string Mpu6050::describe() const {
  return std::string(model_ == MpuModel::kMpu9250 ? "MPU-9250" : "MPU-6050") + " at " +
         hex_byte(options_.address) + " on " + bus_.name();
}

int Mpu6050::fifo_bytes() const {
  return model_ == MpuModel::kMpu9250 ? mpu::kFifoBytes9250 : mpu::kFifoBytes6050;
}

void Mpu6050::initialise() {
  const std::uint8_t a = options_.address;
  const std::uint8_t who = bus_.read_register(a, mpu::kWhoAmI);
  if (who == mpu::kWhoAmI6050) {
    model_ = MpuModel::kMpu6050;
  } else if (who == mpu::kWhoAmI9250) {
    model_ = MpuModel::kMpu9250;
  } else {
    throw BusError(bus_.name() + ": device " + hex_byte(a) + ": WHO_AM_I = " + hex_byte(who) +
                   ", not an MPU-6050 (0x68) or MPU-9250 (0x71)");
  }
  configure();
  initialised_ = true;
}

void Mpu6050::configure() {
  const std::uint8_t a = options_.address;
  // Reset all registers, then wake from the power-on sleep with the PLL on
  // the X gyro as clock (RM 4.28 recommends it for stability). 100 ms after
  // the reset is the wait of the reset sequence in RM 4.28's note.
  bus_.write_register(a, mpu::kPwrMgmt1, mpu::kPwrDeviceReset);
  sleep_(0.1);
  bus_.write_register(a, mpu::kPwrMgmt1, mpu::kPwrClockPllGyroX);
  bus_.write_register(a, mpu::kConfig, static_cast<std::uint8_t>(options_.dlpf));
  bus_.write_register(a, mpu::kSmplrtDiv, static_cast<std::uint8_t>(options_.sample_rate_divider));
  bus_.write_register(a, mpu::kGyroConfig,
                      static_cast<std::uint8_t>(range_code(options_.gyro_range_dps, 250.0) << 3));
  bus_.write_register(a, mpu::kAccelConfig,
                      static_cast<std::uint8_t>(range_code(options_.accel_range_g, 2.0) << 3));
  // Read back one register: a chip that ignores writes (still asleep, wrong
  // device) must not pass as configured.
  const std::uint8_t pwr = bus_.read_register(a, mpu::kPwrMgmt1);
  if (pwr & mpu::kPwrSleep)
    throw BusError(describe() + ": still asleep after wake-up (PWR_MGMT_1 = " + hex_byte(pwr) +
                   ")");
  bus_.write_register(a, mpu::kFifoEn, mpu::kFifoEnAccel | mpu::kFifoEnTemp | mpu::kFifoEnGyro);
  reset_fifo();
}

void Mpu6050::reset_fifo() {
  const std::uint8_t a = options_.address;
  // FIFO_RESET with FIFO_EN: the reset bit clears itself (RM 4.27).
  bus_.write_register(a, mpu::kUserCtrl, mpu::kUserCtrlFifoEn | mpu::kUserCtrlFifoReset);
  last_count_ = -1;
  unchanged_polls_ = 0;
  last_read_t_ = clock_.now();
}

template <class F>
auto Mpu6050::with_retries(F&& f) {
  for (int attempt = 0;; ++attempt) {
    try {
      return f();
    } catch (const BusError& e) {
      ++stats_.bus_errors;
      if (attempt < options_.max_retries) continue;
      if (attempt > options_.max_retries) throw;
      // Retries exhausted: a chip that browned out or was reset by a glitch
      // has lost its configuration; configure it again once and retry.
      APLOOP_LOG(warn, describe() + ": " + e.what() + "; re-initialising");
      ++stats_.reinitialisations;
      configure();
    }
  }
}

ImuReading Mpu6050::decode(const std::uint8_t* b, double t) const {
  ImuReading r;
  r.t = t;
  const double accel_scale = mpu::kStandardGravity / accel_lsb_per_g();
  const double gyro_scale = kDegToRad / gyro_lsb_per_dps();
  for (int i = 0; i < 3; ++i) {
    r.accel[i] = be16(b + 2 * i) * accel_scale;
    r.gyro[i] = be16(b + 8 + 2 * i) * gyro_scale;
  }
  // Temperature: RM 4.18 (MPU-6050) and RM-MPU-9250 4.23 (room temperature
  // offset 21 C, sensitivity 333.87 LSB/C).
  const double raw_t = be16(b + 6);
  r.temperature_c = model_ == MpuModel::kMpu9250 ? raw_t / 333.87 + 21.0 : raw_t / 340.0 + 36.53;
  return r;
}

ImuReading Mpu6050::read_now() {
  APLOOP_CHECK(initialised_, "Mpu6050::initialise() first");
  std::array<std::uint8_t, mpu::kSampleBytes> b{};
  with_retries([&] { bus_.read_registers(options_.address, mpu::kAccelXoutH, b); });
  return decode(b.data(), clock_.now());
}

std::vector<ImuReading> Mpu6050::read() {
  APLOOP_CHECK(initialised_, "Mpu6050::initialise() first");
  const std::uint8_t a = options_.address;
  const double now = clock_.now();
  const double period = 1.0 / rate_hz();
  std::vector<ImuReading> out;

  auto give_up_or_reset = [&](std::size_t& counter, const char* why) {
    ++counter;
    if (++consecutive_resets_ > options_.max_fifo_resets)
      throw BusError(describe() + ": FIFO " + why + " " + std::to_string(consecutive_resets_) +
                     " times in a row");
    APLOOP_LOG(warn, describe() + ": FIFO " + why + ", reset");
    with_retries([&] { reset_fifo(); });
  };

  // Reading INT_STATUS clears it, so each overflow is seen once.
  const std::uint8_t status = with_retries([&] { return bus_.read_register(a, mpu::kIntStatus); });
  std::array<std::uint8_t, 2> cb{};
  with_retries([&] { bus_.read_registers(a, mpu::kFifoCountH, cb); });
  const int count = cb[0] << 8 | cb[1];

  if ((status & mpu::kIntFifoOverflow) || count >= fifo_bytes()) {
    // The chip drops the oldest bytes on overflow, so the FIFO no longer
    // starts at a sample boundary: everything in it is discarded.
    give_up_or_reset(stats_.fifo_overflows, "overflowed");
    return out;
  }
  if (count % mpu::kSampleBytes != 0) {
    // We only ever take whole samples, so a count off the sample grid means
    // the FIFO is corrupted (the stuck-FIFO failure of these chips).
    give_up_or_reset(stats_.fifo_stuck, "count off the sample boundary (stuck)");
    return out;
  }
  if (count == 0) {
    // No sample although several periods passed: the FIFO stopped.
    if (now - last_read_t_ > options_.stuck_polls * period &&
        ++unchanged_polls_ >= options_.stuck_polls)
      give_up_or_reset(stats_.fifo_stuck, "empty for too long (stopped)");
    return out;
  }
  unchanged_polls_ = 0;

  const int samples = count / mpu::kSampleBytes;
  const std::size_t reinit_before = stats_.reinitialisations;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(samples) * mpu::kSampleBytes);
  for (int done = 0; done < samples; done += kBurstSamples) {
    const int n = std::min(kBurstSamples, samples - done);
    std::span<std::uint8_t> chunk(bytes.data() + done * mpu::kSampleBytes,
                                  static_cast<std::size_t>(n) * mpu::kSampleBytes);
    with_retries([&] { bus_.read_registers(a, mpu::kFifoRw, chunk); });
  }
  // A re-initialisation in the middle emptied the FIFO: what was read after
  // it is not sample data.
  if (stats_.reinitialisations != reinit_before) return out;
  // The newest sample was taken at most one period before now; earlier ones
  // are one period apart (the FIFO carries no time stamps).
  out.reserve(samples);
  for (int i = 0; i < samples; ++i)
    out.push_back(decode(bytes.data() + i * mpu::kSampleBytes, now - (samples - 1 - i) * period));
  stats_.samples += out.size();
  consecutive_resets_ = 0;
  last_read_t_ = now;
  return out;
}

MpuSelfTest Mpu6050::self_test() {
  APLOOP_CHECK(initialised_, "Mpu6050::initialise() first");
  MpuSelfTest result;
  if (model_ == MpuModel::kMpu9250) {
    result.supported = false;
    return result;
  }
  const std::uint8_t a = options_.address;
  // RM 4.1: self-test at +-8 g and +-250 deg/s; response = output with the
  // self-test bits set minus output without.
  const Mpu6050Options saved = options_;
  options_.accel_range_g = 8.0;
  options_.gyro_range_dps = 250.0;
  auto average_raw = [&](std::array<double, 6>& raw) {
    raw.fill(0.0);
    constexpr int kReads = 20;
    for (int k = 0; k < kReads; ++k) {
      std::array<std::uint8_t, mpu::kSampleBytes> b{};
      with_retries([&] { bus_.read_registers(a, mpu::kAccelXoutH, b); });
      for (int i = 0; i < 3; ++i) {
        raw[i] += be16(b.data() + 2 * i) / double(kReads);
        raw[3 + i] += be16(b.data() + 8 + 2 * i) / double(kReads);
      }
      sleep_(0.001);
    }
  };
  std::array<double, 6> off{}, on{};
  bus_.write_register(a, mpu::kAccelConfig, 2 << 3);
  bus_.write_register(a, mpu::kGyroConfig, 0);
  sleep_(0.25);  // let the outputs settle after the range change
  average_raw(off);
  bus_.write_register(a, mpu::kAccelConfig, 0xE0 | 2 << 3);
  bus_.write_register(a, mpu::kGyroConfig, 0xE0);
  sleep_(0.25);
  average_raw(on);
  std::array<std::uint8_t, 4> st{};
  with_retries([&] { bus_.read_registers(a, mpu::kSelfTestX, st); });
  for (int i = 0; i < 3; ++i) {
    // XA_TEST = XA_TEST[4:2] (SELF_TEST_X bits 7:5) | XA_TEST[1:0] (SELF_TEST_A).
    const int a_test = ((st[i] >> 3) & 0x1C) | ((st[3] >> (4 - 2 * i)) & 0x03);
    const int g_test = st[i] & 0x1F;
    // Factory trim (PS-MPU-6000A rev 3.4 / RM 4.1 formulas); 0 when the
    // trim register is 0. The Y gyro trim is negative.
    const double ft_a =
        a_test == 0 ? 0.0 : 4096.0 * 0.34 * std::pow(0.92 / 0.34, (a_test - 1) / 30.0);
    const double ft_g =
        g_test == 0 ? 0.0 : (i == 1 ? -1.0 : 1.0) * 25.0 * 131.0 * std::pow(1.046, g_test - 1);
    const double str_a = on[i] - off[i];
    const double str_g = on[3 + i] - off[3 + i];
    result.accel_change[i] = ft_a == 0.0 ? NAN : (str_a - ft_a) / ft_a;
    result.gyro_change[i] = ft_g == 0.0 ? NAN : (str_g - ft_g) / ft_g;
  }
  options_ = saved;
  configure();
  return result;
}

}  // namespace aploop::robot
