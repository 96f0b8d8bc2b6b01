// libFuzzer target for the MCAP reader: any byte string either reads (every
// message handed to the visitor lies inside the input or inside a chunk the
// reader inflated, and its channel was defined before it) or throws
// aploop::Error; nothing else (crash, other exception) is allowed.
#include <cstddef>
#include <cstdint>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/fleet/mcap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    std::set<std::uint16_t> channels;
    aploop::fleet::McapVisitor visitor;
    visitor.on_channel = [&](const aploop::fleet::McapChannel& c) { channels.insert(c.id); };
    std::uint64_t messages = 0;
    visitor.on_message = [&](const aploop::fleet::McapMessage& m) {
      if (!channels.contains(m.channel_id)) __builtin_trap();
      // Touch every byte, so ASan sees a message that points outside memory.
      volatile std::uint8_t sum = 0;
      for (const std::uint8_t b : m.data) sum = sum + b;
      ++messages;
    };
    const auto summary = aploop::fleet::read_mcap_bytes({data, size}, "fuzz", visitor);
    if (summary.message_count != messages) __builtin_trap();
  } catch (const aploop::Error&) {
  }
  return 0;
}
