// libFuzzer target for the --faults list of `aploop execute`
// ("slip=0.2,push=0.1"): any text either parses into rates that pass
// validate() and read back the same from to_string(), or throws
// aploop::Error; nothing else is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/exec/faults.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto rates =
        aploop::exec::parse_faults(std::string_view(reinterpret_cast<const char*>(data), size));
    if (!rates.validate().empty()) __builtin_trap();
    const std::string text = aploop::exec::to_string(rates);
    if (text != "none" && aploop::exec::to_string(aploop::exec::parse_faults(text)) != text)
      __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
