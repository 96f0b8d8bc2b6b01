#pragma once
// Run-time dispatch over the ROS 2 message types of fleet/messages.hpp, for
// tools that learn a type from a name (`aploop topic pub TOPIC TYPE`) or
// from discovery (`aploop topic echo`): visit_message_type() calls a
// generic lambda with the C++ type of the name.

#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "aploop/fleet/messages.hpp"

namespace aploop::fleet {

using MessageTypes =
    std::tuple<msg::Time, msg::Header, msg::Point, msg::Quaternion, msg::Vector3, msg::Pose,
               msg::PoseStamped, msg::Twist, msg::Transform, msg::TransformStamped,
               msg::PoseWithCovariance, msg::TwistWithCovariance, msg::Imu, msg::Image,
               msg::PointField, msg::PointCloud2, msg::Odometry, msg::TFMessage>;

/// True when `name` names T: its ROS 2 name ("geometry_msgs/msg/Pose"), the
/// short form ros2 tools accept ("geometry_msgs/Pose") or its DDS name.
template <class T>
bool names_message_type(std::string_view name) {
  const Ros2TypeName n = ros2_type_name<T>();
  if (name == n.ros || name == n.dds) return true;
  const std::size_t msg = n.ros.find("/msg/");
  return name.size() + 4 == n.ros.size() && name.substr(0, msg) == n.ros.substr(0, msg) &&
         name.size() > msg && name[msg] == '/' && name.substr(msg + 1) == n.ros.substr(msg + 5);
}

/// Calls `f.template operator()<T>()` for the type T that `name` names;
/// false when no type has that name.
template <class F>
bool visit_message_type(std::string_view name, F&& f) {
  return std::apply(
      [&](auto... tag) {
        return ((names_message_type<decltype(tag)>(name)
                     ? (f.template operator()<decltype(tag)>(), true)
                     : false) ||
                ...);
      },
      MessageTypes{});
}

/// The ROS 2 names of every type, in MessageTypes order.
inline std::vector<std::string> message_type_names() {
  return std::apply(
      [](auto... tag) {
        return std::vector<std::string>{std::string(ros2_type_name<decltype(tag)>().ros)...};
      },
      MessageTypes{});
}

}  // namespace aploop::fleet
