// libFuzzer target for the OCamCalib calib_results.txt parser: any byte
// string parses into a valid polynomial model or throws aploop::Error; a
// parsed model must construct and project without crashing.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto calib = aploop::camera::parse_ocamcalib(text, "fuzz");
    if (calib.params.pol.empty() || calib.params.width <= 0) __builtin_trap();
    aploop::camera::PolynomialCamera cam(calib.params);
    const auto b = cam.unproject({cam.width() / 2.0 + 3.0, cam.height() / 2.0});
    if (!b.bearing.allFinite()) __builtin_trap();
    const auto p = cam.project(Eigen::Vector3d(1.0, 0.5, -0.2));
    if (!p.pixel.allFinite()) __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
