#pragma once
// The transport over Eclipse Cyclone DDS (its C API, kept out of this
// header): ROS 2 topics "rt/<name>" with ROS 2's DDS type names, XCDR1
// little-endian samples of keyless final types as rmw_cyclonedds_cpp sends
// them, one DDS participant per transport. Cyclone reads its configuration
// (network interface, peers) from CYCLONEDDS_URI as it does under ROS 2.

#include <memory>
#include <string>
#include <string_view>

#include "aploop/fleet/transport.hpp"

namespace aploop::fleet {

/// ROS 2's largest usable domain id (ROS 2's "domain id" page: 0-101 and
/// 215-232 are safe on Linux, larger ones overflow the port mapping).
inline constexpr int kMaxRosDomainId = 232;

/// The domain from ROS_DOMAIN_ID (unset or empty: 0, as ROS 2); throws Error
/// naming the variable when it is not an integer in [0, 232].
[[nodiscard]] int ros_domain_id_from_environment();

struct DdsOptions {
  TransportOptions transport;
  /// DDS domain; -1 takes it from ROS_DOMAIN_ID.
  int domain = -1;
  [[nodiscard]] std::string validate(std::string_view owner = "dds") const;
};

/// Creates the DDS participant; throws Error when Cyclone cannot (no usable
/// network interface, a bad CYCLONEDDS_URI), with Cyclone's reason.
[[nodiscard]] std::unique_ptr<Transport> make_dds_transport(const DdsOptions& options = {});

}  // namespace aploop::fleet
