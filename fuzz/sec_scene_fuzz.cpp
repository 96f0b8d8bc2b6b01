// libFuzzer target for the JSON scene loader: any byte string either parses
// into a scene that passes validate() and survives a JSON round trip, or
// throws aploop::Error; nothing else (crash, other exception) is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/structure.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto scene = aploop::sec::parse_scene(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
    scene.validate("fuzz");
    for (std::size_t i = 0; i < scene.size(); ++i) (void)aploop::sec::decompose(scene, i);
    const auto again = aploop::sec::parse_scene(aploop::sec::scene_to_json(scene), "roundtrip");
    if (!again.same_state(scene)) __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
