#pragma once
// Fault injection for simulated IMUs (the robot file's `imu_nan_after_s` /
// `imu_stop_after_s` on sim_quadrotor, `nan_after_s` / `stop_after_s` on
// sim_imu): the IMU goes on sampling but, from a time on, returns NaN in
// every sample or delivers nothing, as a MEMS part does when its bus or its
// supply fails. What the robot must survive (ImuNode, the estimators and the
// controller's IMU-loss landing), tested without touching the drivers.

#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/robot/imu.hpp"

namespace aploop::robot {

struct ImuFaultOptions {
  /// Samples stamped at or after this time [s, graph clock] are NaN.
  double nan_after_s = std::numeric_limits<double>::infinity();
  /// Samples stamped at or after this time are not delivered (the IMU stops).
  double stop_after_s = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool any() const;
  [[nodiscard]] std::string validate(std::string_view owner = "imu fault") const;
};

/// Wraps an IMU and applies ImuFaultOptions to what it reads.
class FaultyImu final : public Imu {
 public:
  FaultyImu(std::shared_ptr<Imu> imu, ImuFaultOptions faults);
  std::vector<ImuReading> read() override;
  [[nodiscard]] double rate_hz() const override { return imu_->rate_hz(); }
  [[nodiscard]] std::string describe() const override { return imu_->describe(); }

 private:
  std::shared_ptr<Imu> imu_;
  ImuFaultOptions faults_;
};

}  // namespace aploop::robot
