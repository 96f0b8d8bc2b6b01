// libFuzzer target for the EVO input parsers (EuRoC image list, IMU log,
// times.txt) and the PLY reader: any byte string either parses into a
// consistent result or throws aploop::Error. cam0/sensor.yaml has its own
// target, euroc_sensor_yaml_fuzz.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/vo/dataset.hpp"
#include "aploop/vo/frame_source.hpp"
#include "aploop/vo/point_cloud.hpp"

namespace {

template <typename Fn>
void guarded(Fn fn) {
  try {
    fn();
  } catch (const aploop::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aploop::vo;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  guarded([&] {
    const ImageList list = parse_euroc_image_list(text, "fuzz");
    for (const auto& e : list.entries) {
      if (e.stamp_ns < 0 || e.filename.empty() || e.line == 0) __builtin_trap();
      if (e.t != ns_to_seconds(e.stamp_ns)) __builtin_trap();
    }
    const std::size_t steps = list.entries.empty() ? 0 : list.entries.size() - 1;
    if (list.order.duplicates + list.order.decreasing > steps) __builtin_trap();
  });
  guarded([&] {
    const ImuLog log = parse_euroc_imu(text, "fuzz");
    if (log.samples.size() != log.stamps_ns.size()) __builtin_trap();
    for (const auto& s : log.samples) {
      if (!s.gyro.allFinite() || !s.accel.allFinite() || !std::isfinite(s.t)) __builtin_trap();
    }
  });
  guarded([&] {
    for (const auto ns : parse_times_txt(text, "fuzz")) {
      if (ns < 0) __builtin_trap();
    }
  });
  guarded([&] {
    const PointCloud cloud = parse_ply(text, "fuzz");
    for (const auto& p : cloud.points) {
      if (!p.position.allFinite() || !(p.depth_sigma >= 0)) __builtin_trap();
    }
  });
  return 0;
}
