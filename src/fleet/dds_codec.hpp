#pragma once
// Between our message structs (fleet/messages.hpp) and the C structs idlc
// generates from src/fleet/idl. Private to the DDS transport: this is the
// one header outside the .cpp files that sees Cyclone's types.

#include <dds/dds.h>

#include <functional>
#include <typeinfo>

namespace aploop::fleet {

struct DdsCodec {
  const dds_topic_descriptor_t* descriptor = nullptr;
  /// Converts `message` (our struct) to its C struct, borrowing its strings
  /// and buffers, and writes it.
  dds_return_t (*write)(dds_entity_t writer, const void* message) = nullptr;
  /// Converts a C sample to our struct and passes it to `sink`.
  void (*deliver)(const void* sample, const std::function<void(const void*)>& sink) = nullptr;
};

/// The codec of message type `type`, or nullptr when it has no IDL here.
[[nodiscard]] const DdsCodec* find_dds_codec(const std::type_info& type);

}  // namespace aploop::fleet
