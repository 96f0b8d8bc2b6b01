#pragma once
// ROS 2 names and their DDS topic names. A ROS 2 node sees our topics only if
// the names follow its rules: a fully qualified name "/<robot>/<topic>" is
// published on the DDS topic "rt/<robot>/<topic>" (the "rt" prefix marks ROS
// topics in rmw_cyclonedds_cpp; services use "rq"/"rr"). The rules checked
// are those of rcl's name validation (rmw_validate_full_topic_name): tokens
// of [A-Za-z0-9_] separated by single '/', no token starting with a digit,
// no "__", no trailing '/'.

#include <string>
#include <string_view>

namespace aploop::fleet {

/// "" when `name` is a valid relative or absolute ROS 2 topic name, else why
/// not ("must not contain '//'").
[[nodiscard]] std::string topic_name_problem(std::string_view name);

/// "" when `name` is a valid robot name: one token, used as the namespace.
[[nodiscard]] std::string robot_name_problem(std::string_view name);

/// The fully qualified ROS 2 name: "/<robot>/<topic>" for a relative topic,
/// `topic` itself when it is absolute. Throws aploop::Error naming the bad
/// part when either name is invalid.
[[nodiscard]] std::string qualified_topic(std::string_view robot, std::string_view topic);

/// The DDS topic name of a fully qualified ROS 2 topic: "/a/b" -> "rt/a/b".
[[nodiscard]] std::string dds_topic_name(std::string_view qualified);

/// The ROS 2 name of a DDS topic ("rt/a/b" -> "/a/b"); "" when the DDS topic
/// is not a ROS 2 topic (discovery shows those under their DDS name).
[[nodiscard]] std::string ros_topic_from_dds(std::string_view dds_name);

}  // namespace aploop::fleet
