#pragma once
// ROS 2 recordings in MCAP, as rosbag2's MCAP storage writes them: the ros2
// profile, one ros2msg schema per message type, one channel per topic, CDR
// messages. Foxglove, Lichtblick and `ros2 bag play` open these files.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "aploop/fleet/mcap.hpp"
#include "aploop/fleet/ros2_cdr.hpp"

namespace aploop::fleet {

/// Nanoseconds of a ROS 2 stamp, and back.
std::uint64_t to_nanoseconds(const msg::Time& t);
msg::Time to_ros_time(double seconds);

class Ros2BagWriter {
 public:
  /// Writes to `path` (give a staged path: the file is complete only after
  /// close()).
  explicit Ros2BagWriter(const std::filesystem::path& path, McapWriterOptions options = {});

  /// Records `message` on `topic` (a fully qualified ROS 2 name) at `log_time_ns`.
  template <class T>
  void write(std::string_view topic, const T& message, std::uint64_t log_time_ns) {
    write_cdr(topic, ros2_type_name<T>().ros, to_cdr(message), log_time_ns);
  }
  /// Records an already encoded CDR sample of ROS 2 type `ros_type`.
  void write_cdr(std::string_view topic, std::string_view ros_type,
                 std::span<const std::uint8_t> cdr, std::uint64_t log_time_ns,
                 std::uint64_t publish_time_ns = 0);
  void close();
  [[nodiscard]] std::uint64_t message_count() const { return writer_.message_count(); }

 private:
  McapWriter writer_;
  std::map<std::string, std::uint16_t, std::less<>> channels_;  // topic -> channel
  std::map<std::string, std::string, std::less<>> topic_types_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
};

/// One recorded message of a ROS 2 bag.
struct Ros2BagMessage {
  std::string_view topic;
  std::string_view ros_type;  ///< "geometry_msgs/msg/PoseStamped"
  std::uint64_t log_time_ns = 0;
  std::span<const std::uint8_t> cdr;
};

/// Reads a ROS 2 MCAP recording front to back (read_mcap's checks), handing
/// each message to `on_message` with its topic and type. Throws
/// aploop::Error naming the file and byte when the file is broken, or a
/// channel whose encoding is not cdr.
McapSummary read_ros2_bag(const std::filesystem::path& path,
                          const std::function<void(const Ros2BagMessage&)>& on_message);

}  // namespace aploop::fleet
