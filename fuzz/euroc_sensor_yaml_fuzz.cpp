// libFuzzer target for the Kalibr cam0/sensor.yaml reader (yaml-cpp inside):
// any byte string either parses into a consistent result or throws
// aploop::Error with one line that starts with the source name. yaml-cpp's
// own exceptions must never escape, and deep nesting must not overflow the
// stack.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/vo/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aploop::vo;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const CameraSensorYaml y = parse_camera_sensor_yaml(text, "fuzz.yaml");
    for (const auto* T : {&y.T_BS, &y.aploop_T_BS}) {
      if (!*T) continue;
      const auto& M = (*T)->matrix();
      if (!M.allFinite()) __builtin_trap();
      // A rigid transform: last row 0 0 0 1 and a proper rotation.
      if (std::abs(M(3, 3) - 1.0) > 1e-9 || (*T)->linear().determinant() <= 0) __builtin_trap();
    }
    if (y.rate_hz && !(std::isfinite(*y.rate_hz) && *y.rate_hz > 0)) __builtin_trap();
    // A calibration name comes with the line it was read from, and only then.
    if (y.aploop_calibration.empty() != (y.aploop_calibration_line == 0)) __builtin_trap();
  } catch (const aploop::Error& e) {
    const std::string_view msg = e.what();
    if (!msg.starts_with("fuzz.yaml") || msg.find('\n') != std::string_view::npos) {
      __builtin_trap();
    }
  }
  return 0;
}
