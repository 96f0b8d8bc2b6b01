#pragma once
// The serialized form of a sample as Cyclone DDS puts it on the wire, for the
// CDR layout tests: written through a real writer and taken back as CDR by
// a reader of the same participant (dds_takecdr), encapsulation header
// included. Private to the fleet module and its tests; DDS-free.

#include <cstdint>
#include <string>
#include <typeinfo>
#include <vector>

#include "aploop/fleet/transport.hpp"

namespace aploop::fleet {

/// Throws Error when Cyclone fails (no network, the sample does not arrive
/// within a second).
std::vector<std::uint8_t> dds_serialized(const MessageType& type, const void* message, int domain);

template <class T>
std::vector<std::uint8_t> dds_serialized(const T& message, int domain) {
  return dds_serialized(MessageType::of<T>(), &message, domain);
}

/// What the idlc-generated topic descriptor of a type declares: its DDS type
/// name and the number of key fields (ROS 2 types have none).
struct DdsTypeFacts {
  std::string type_name;
  std::uint32_t keys = 0;
};
/// Throws InternalError for a type without IDL.
DdsTypeFacts dds_type_facts(const std::type_info& type);

}  // namespace aploop::fleet
