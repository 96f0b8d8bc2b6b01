// libFuzzer target for the trajectory readers (TUM and EuRoC): any byte
// string either parses into a consistent trajectory or throws aploop::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/eval/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (int format = 0; format < 2; ++format) {
    try {
      const auto t = format == 0 ? aploop::eval::parse_tum(text, "fuzz")
                                 : aploop::eval::parse_euroc(text, "fuzz");
      if (t.stamps.size() != t.poses.size() || t.empty()) __builtin_trap();
      for (std::size_t i = 1; i < t.size(); ++i) {
        if (!(t.stamps[i] > t.stamps[i - 1])) __builtin_trap();
      }
      for (const auto& T : t.poses) {
        if (!T.matrix().allFinite()) __builtin_trap();
      }
    } catch (const aploop::Error&) {
    }
  }
  return 0;
}
