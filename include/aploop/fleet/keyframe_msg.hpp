#pragma once
// The keyframe on the wire (issue 13, map sharing): aploop_msgs/msg/Keyframe,
// an aploop-specific message type (src/fleet/idl/aploop_msgs.idl), not a
// ROS 2 standard one. It carries fleet::Keyframe field for field, published
// reliable on "/<robot>/keyframes" (keyframe_topic()), so the merging node
// (`aploop fleet merge`) can run in another process or on another host.
// Written in ROS 2's style (DDS name aploop_msgs::msg::dds_::Keyframe_,
// keyless, XCDR1), so a ROS 2 package with the .msg of docs/fleet.md would
// read it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/keyframe.hpp"
#include "aploop/fleet/messages.hpp"
#include "aploop/fleet/qos.hpp"

namespace aploop::fleet::msg {

struct KeyframeFeature {
  Vector3 bearing;
  std::array<std::uint8_t, 32> descriptor{};
  double rho = 0.0;
  double rho_variance = 0.0;
  std::int32_t track_id = -1;
  friend bool operator==(const KeyframeFeature&, const KeyframeFeature&) = default;
};

struct MapPoint {
  std::int64_t id = -1;
  Point position;
  double sigma = 0.0;
  friend bool operator==(const MapPoint&, const MapPoint&) = default;
};

struct Keyframe {
  Header header;  ///< stamp; frame_id "<robot>/odom".
  std::string robot;
  std::uint64_t session = 0;
  std::uint64_t id = 0;
  Pose odom_body;
  Pose body_cam;
  std::vector<KeyframeFeature> features;
  std::vector<MapPoint> map_points;
  friend bool operator==(const Keyframe&, const Keyframe&) = default;
};

/// "" when the keyframe can be used (finite, unit quaternions, and
/// fleet::Keyframe::validate() of its conversion), else the first problem.
/// In namespace msg so that Subscription's check finds it by ADL.
std::string message_problem(const Keyframe& m);

}  // namespace aploop::fleet::msg

namespace aploop::fleet {

template <>
struct Ros2Type<msg::Keyframe> {
  static constexpr Ros2TypeName name{"aploop_msgs::msg::dds_::Keyframe_",
                                     "aploop_msgs/msg/Keyframe"};
};

/// The keyframe topic's QoS, writers and readers alike: reliable,
/// transient-local, keep-last 100 (about 50 s of keyframes, 2-4 MB). Not
/// ROS 2's default depth 10: a writer's keep-last history is all it can
/// resend, and with 10 a 10 s link cut lost a third of a robot's keyframes
/// (bench/fleet_netns_faults.sh); transient-local hands the history to a
/// merging node that starts or restarts late.
[[nodiscard]] Qos keyframe_qos();

/// The keyframes of robot `robot`: "/<robot>/keyframes" (DDS "rt/<robot>/keyframes").
[[nodiscard]] std::string keyframe_topic(std::string_view robot);

/// The robot name of a keyframe topic ("/wheelpi1/keyframes" -> "wheelpi1"),
/// "" when `topic` is not one.
[[nodiscard]] std::string keyframe_topic_robot(std::string_view topic);

/// Bytes of the message's serialised payload on the wire (XCDR1 with its
/// 4-byte encapsulation header, as ROS 2 sends it), without RTPS framing:
/// what the keyframe topic's traffic is made of.
[[nodiscard]] std::size_t cdr_size(const msg::Keyframe& message);

[[nodiscard]] msg::Keyframe to_message(const Keyframe& keyframe);
/// The stamp comes back at the nanosecond resolution of header.stamp.
[[nodiscard]] Keyframe from_message(const msg::Keyframe& message);

}  // namespace aploop::fleet
