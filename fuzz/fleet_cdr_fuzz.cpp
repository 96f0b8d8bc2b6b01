// libFuzzer target for the ROS 2 CDR decoder: any byte string, decoded as
// each message type, either decodes (and then re-encodes to a sample that
// decodes to the same message) or throws aploop::Error; nothing else.
#include <cstddef>
#include <cstdint>

#include "aploop/core/error.hpp"
#include "aploop/fleet/ros2_cdr.hpp"

namespace {

template <class T>
void one(std::span<const std::uint8_t> bytes) {
  try {
    const T m = aploop::fleet::from_cdr<T>(bytes, "fuzz");
    const T again = aploop::fleet::from_cdr<T>(aploop::fleet::to_cdr(m), "fuzz again");
    // NaN payloads compare unequal: compare the encodings instead.
    if (aploop::fleet::to_cdr(again) != aploop::fleet::to_cdr(m)) __builtin_trap();
  } catch (const aploop::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace msg = aploop::fleet::msg;
  const std::span<const std::uint8_t> b(data, size);
  one<msg::PoseStamped>(b);
  one<msg::Imu>(b);
  one<msg::Image>(b);
  one<msg::PointCloud2>(b);
  one<msg::Odometry>(b);
  one<msg::TFMessage>(b);
  return 0;
}
