#pragma once
// Registers of the InvenSense MPU-6000/MPU-6050 (Register Map and
// Descriptions, RM-MPU-6000A-00 rev 4.2); the MPU-9250's accelerometer and
// gyroscope block uses the same addresses (RM-MPU-9250A-00 rev 1.6), except
// for the self-test registers and its WHO_AM_I value.

#include <cstdint>

namespace aploop::robot::mpu {

// [m/s^2]: the datasheet's g, what one g of the range settings means.
inline constexpr double kStandardGravity = 9.80665;

inline constexpr std::uint8_t kSelfTestX = 0x0D;  // XA_TEST[4:2] | XG_TEST[4:0] (sec. 4.1)
inline constexpr std::uint8_t kSelfTestY = 0x0E;
inline constexpr std::uint8_t kSelfTestZ = 0x0F;
inline constexpr std::uint8_t kSelfTestA = 0x10;    // XA_TEST[1:0] at bits 5:4, Y at 3:2, Z at 1:0
inline constexpr std::uint8_t kSmplrtDiv = 0x19;    // sample rate = gyro rate / (1 + div) (4.2)
inline constexpr std::uint8_t kConfig = 0x1A;       // DLPF_CFG bits 2:0 (4.3)
inline constexpr std::uint8_t kGyroConfig = 0x1B;   // XG_ST YG_ST ZG_ST bits 7:5, FS_SEL 4:3 (4.4)
inline constexpr std::uint8_t kAccelConfig = 0x1C;  // XA_ST YA_ST ZA_ST bits 7:5, AFS_SEL 4:3 (4.5)
inline constexpr std::uint8_t kFifoEn = 0x23;       // (4.7)
inline constexpr std::uint8_t kFifoEnTemp = 0x80;
inline constexpr std::uint8_t kFifoEnGyro = 0x70;  // XG YG ZG
inline constexpr std::uint8_t kFifoEnAccel = 0x08;
inline constexpr std::uint8_t kIntStatus = 0x3A;  // FIFO_OFLOW_INT bit 4 (4.16)
inline constexpr std::uint8_t kIntFifoOverflow = 0x10;
inline constexpr std::uint8_t kAccelXoutH =
    0x3B;  // accel x,y,z, temp, gyro x,y,z: 14 bytes big endian
inline constexpr std::uint8_t kUserCtrl = 0x6A;  // FIFO_EN bit 6, FIFO_RESET bit 2 (4.27)
inline constexpr std::uint8_t kUserCtrlFifoEn = 0x40;
inline constexpr std::uint8_t kUserCtrlFifoReset = 0x04;
inline constexpr std::uint8_t kPwrMgmt1 =
    0x6B;  // DEVICE_RESET bit 7, SLEEP bit 6, CLKSEL 2:0 (4.28)
inline constexpr std::uint8_t kPwrDeviceReset = 0x80;
inline constexpr std::uint8_t kPwrSleep = 0x40;
inline constexpr std::uint8_t kPwrClockPllGyroX = 0x01;  // recommended over the 8 MHz oscillator
inline constexpr std::uint8_t kFifoCountH = 0x72;        // FIFO_COUNT[15:8], then [7:0] (4.30)
inline constexpr std::uint8_t kFifoRw = 0x74;            // (4.31)
inline constexpr std::uint8_t kWhoAmI = 0x75;            // (4.32)
inline constexpr std::uint8_t kWhoAmI6050 = 0x68;
inline constexpr std::uint8_t kWhoAmI9250 = 0x71;

/// One FIFO sample with accel, temperature and gyro enabled: the FIFO holds
/// them in register order 59..72 (4.7), 14 bytes.
inline constexpr int kSampleBytes = 14;
/// FIFO size: 1024 bytes on the MPU-6050 (product spec PS-MPU-6000A rev 3.4,
/// 7.17), 512 on the MPU-9250 (PS-MPU-9250A rev 1.1, 4.17).
inline constexpr int kFifoBytes6050 = 1024;
inline constexpr int kFifoBytes9250 = 512;

}  // namespace aploop::robot::mpu
