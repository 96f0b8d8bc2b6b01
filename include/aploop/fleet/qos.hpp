#pragma once
// Quality of service of a topic, as the subset of DDS QoS that ROS 2 exposes
// (rmw_qos_profile_t: reliability, history depth, durability). The two
// profiles are ROS 2's: `default` (rmw_qos_profile_default: reliable,
// keep-last 10, volatile) for state, `sensor_data`
// (rmw_qos_profile_sensor_data: best-effort, keep-last 5, volatile) for
// streams where the newest sample matters more than every sample.
//
// Matching follows DDS's request/offered rule: a reader is matched with a
// writer only when the writer offers at least what the reader requests
// (reliable >= best-effort, transient-local >= volatile). So a reliable
// reader never sees a best-effort writer, while a best-effort reader
// accepts both; both transports apply the same rule.

#include <cstddef>
#include <string>
#include <string_view>

namespace aploop::fleet {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

struct Qos {
  Reliability reliability = Reliability::kReliable;
  /// Keep-last history depth: samples a writer keeps for late acknowledgement
  /// and a reader keeps until they are taken (older ones are replaced).
  std::size_t depth = 10;
  /// Transient-local: a writer keeps its last `depth` samples for readers
  /// that join later (ROS 2 uses it for /tf_static and latched topics).
  Durability durability = Durability::kVolatile;

  /// rmw_qos_profile_default.
  static Qos defaults() { return {}; }
  /// rmw_qos_profile_sensor_data.
  static Qos sensor_data() { return {Reliability::kBestEffort, 5, Durability::kVolatile}; }
  /// A profile by name: "default" or "sensor_data"; throws Error otherwise.
  static Qos profile(std::string_view name);

  /// True when a reader asking for `requested` is matched with a writer
  /// offering `offered` (the DDS request/offered rule above).
  static bool compatible(const Qos& offered, const Qos& requested);

  [[nodiscard]] std::string validate(std::string_view owner = "qos") const;
  /// "reliable, keep-last 10, volatile".
  [[nodiscard]] std::string describe() const;
  friend bool operator==(const Qos&, const Qos&) = default;
};

}  // namespace aploop::fleet
