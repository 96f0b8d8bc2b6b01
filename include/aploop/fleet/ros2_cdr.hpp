#pragma once
// The ROS 2 messages of messages.hpp in CDR, byte for byte as rmw_cyclonedds_cpp
// sends them and rosbag2 records them (cdr.hpp has the encoding rules), and
// their ROS 2 message definitions ("ros2msg", the schema encoding of MCAP's
// ros2 profile) so a recording is self-describing for Foxglove and ros2 bag.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/messages.hpp"

namespace aploop::fleet {

/// Encodes a message as a CDR sample (encapsulation header included).
template <class T>
std::vector<std::uint8_t> to_cdr(const T& message);

/// Decodes a CDR sample; throws aploop::Error naming `what`, the byte and the
/// field when it is truncated, malformed or has bytes left over.
template <class T>
T from_cdr(std::span<const std::uint8_t> sample, std::string_view what);

/// The ros2msg schema of a message type as MCAP's ros2 profile stores it:
/// the type's .msg text, then every nested type's, each behind a line of 80
/// '=' and "MSG: <package>/<Type>". "" for a name that is not one of
/// messages.hpp's types ("geometry_msgs/msg/PoseStamped" is).
std::string ros2msg_schema(std::string_view ros_type_name);

/// Every ROS 2 type name that to_cdr/from_cdr and ros2msg_schema know.
std::vector<std::string_view> known_ros2_types();

}  // namespace aploop::fleet
