// libFuzzer target for the robot description reader (robots/*.yaml): any
// byte string either parses without problems into a description whose graph
// can be drawn, or records its problems (then throw_if_any throws
// aploop::Error); nothing else (crash, YAML exception, other exception) is
// allowed. Calibration files named in the input are not opened by parsing.
#include <cstddef>
#include <cstdint>
#include <string>

#include "aploop/core/error.hpp"
#include "aploop/robot/description.hpp"
#include "aploop/robot/problems.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  aploop::robot::Problems problems("fuzz.yaml");
  try {
    const auto description = aploop::robot::parse_robot_description(text, "fuzz.yaml", problems);
    if (problems.empty()) {
      (void)aploop::robot::description_dot(description);
    } else {
      bool thrown = false;
      try {
        problems.throw_if_any();
      } catch (const aploop::Error&) {
        thrown = true;
      }
      if (!thrown) __builtin_trap();  // problems must become an Error
    }
  } catch (const aploop::Error&) {
  }
  return 0;
}
