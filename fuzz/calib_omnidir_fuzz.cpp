// libFuzzer target for the OpenCV omnidir YAML reader (read through
// cv::FileStorage, which needs a file): any byte string either reads into a
// valid unified model or throws aploop::Error; OpenCV's own exceptions
// (malformed matrices, YAML syntax) must not escape.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("aploop_omnidir_fuzz_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto calib = aploop::camera::read_omnidir_yaml(file, cv::Size(64, 48));
    if (calib.params.width <= 0 || calib.params.height <= 0) __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
