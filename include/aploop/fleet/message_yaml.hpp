#pragma once
// Messages as YAML text, the way ROS 2's command-line tools show and take
// them: to_yaml() prints a sample as `ros2 topic echo` does (one
// "field: value" per line, nested messages indented by two, array elements
// as "- value"), from_yaml() reads the flow or block YAML that `ros2 topic
// pub` takes ("{pose: {position: {x: 1.0}}}"): fields not given keep the
// .msg defaults, an unknown field or a value of the wrong kind is an Error
// naming the field.

#include <cstddef>
#include <string>
#include <string_view>

namespace aploop::fleet {

struct YamlOptions {
  /// Arrays and sequences longer than this print as
  /// "'<sequence type: uint8, length: 921600>'" (ros2 topic echo --no-arr
  /// style), so an image does not flood the terminal; 0 prints everything.
  std::size_t max_array = 32;
};

/// Defined for every type of fleet/message_types.hpp.
template <class T>
std::string to_yaml(const T& message, const YamlOptions& options = {});

/// Throws Error "<what>: <field path>: <problem>" on bad input.
template <class T>
T from_yaml(std::string_view text, std::string_view what = "values");

}  // namespace aploop::fleet
