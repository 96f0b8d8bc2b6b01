#include "aploop/robot/imu_fault.hpp"

#include <cmath>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::robot {

bool ImuFaultOptions::any() const {
  return std::isfinite(nan_after_s) || std::isfinite(stop_after_s);
}

std::string ImuFaultOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(!std::isnan(nan_after_s) && nan_after_s >= 0, "nan_after_s", nan_after_s, ">= 0");
  v.check(!std::isnan(stop_after_s) && stop_after_s >= 0, "stop_after_s", stop_after_s, ">= 0");
  return v.message();
}

FaultyImu::FaultyImu(std::shared_ptr<Imu> imu, ImuFaultOptions faults)
    : imu_(std::move(imu)), faults_(faults) {
  APLOOP_CHECK(imu_ != nullptr);
  require_valid(faults_.validate());
}

std::vector<ImuReading> FaultyImu::read() {
  std::vector<ImuReading> samples = imu_->read();
  std::erase_if(samples, [&](const ImuReading& r) { return r.t >= faults_.stop_after_s; });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (ImuReading& r : samples)
    if (r.t >= faults_.nan_after_s) r.gyro.x() = r.accel.z() = nan;
  return samples;
}

}  // namespace aploop::robot
