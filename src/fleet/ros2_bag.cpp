#include "aploop/fleet/ros2_bag.hpp"

#include <cmath>

#include "aploop/core/error.hpp"

namespace aploop::fleet {

std::uint64_t to_nanoseconds(const msg::Time& t) {
  if (t.sec < 0) return 0;  // before the epoch: not representable as an MCAP time
  return static_cast<std::uint64_t>(t.sec) * 1'000'000'000ull + t.nanosec;
}

msg::Time to_ros_time(double seconds) {
  APLOOP_CHECK(std::isfinite(seconds), "a stamp must be finite");
  const double whole = std::floor(seconds);
  auto nanosec = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int64_t>(whole);
  if (nanosec >= 1'000'000'000) {
    nanosec -= 1'000'000'000;
    ++sec;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(nanosec)};
}

Ros2BagWriter::Ros2BagWriter(const std::filesystem::path& path, McapWriterOptions options)
    : writer_(path, [&] {
        options.profile = "ros2";
        return options;
      }()) {}

void Ros2BagWriter::write_cdr(std::string_view topic, std::string_view ros_type,
                              std::span<const std::uint8_t> cdr, std::uint64_t log_time_ns,
                              std::uint64_t publish_time_ns) {
  auto it = channels_.find(topic);
  if (it == channels_.end()) {
    const std::string schema = ros2msg_schema(ros_type);
    APLOOP_CHECK(!schema.empty(), "no ros2msg schema for " + std::string(ros_type));
    const std::uint16_t schema_id = writer_.add_schema(
        std::string(ros_type), "ros2msg", std::vector<std::uint8_t>(schema.begin(), schema.end()));
    it = channels_
             .emplace(std::string(topic), writer_.add_channel(schema_id, std::string(topic), "cdr"))
             .first;
    topic_types_.emplace(std::string(topic), std::string(ros_type));
  } else if (topic_types_.find(topic)->second != ros_type) {
    throw Error("recording: topic " + std::string(topic) + " carries " +
                topic_types_.find(topic)->second + ", not " + std::string(ros_type));
  }
  writer_.write({it->second, sequence_[it->second]++, log_time_ns,
                 publish_time_ns == 0 ? log_time_ns : publish_time_ns, cdr});
}

void Ros2BagWriter::close() { writer_.close(); }

McapSummary read_ros2_bag(const std::filesystem::path& path,
                          const std::function<void(const Ros2BagMessage&)>& on_message) {
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  McapVisitor v;
  v.on_schema = [&](const McapSchema& s) { schemas[s.id] = s; };
  v.on_channel = [&](const McapChannel& c) {
    if (c.message_encoding != "cdr") {
      throw Error(path.string() + ": channel " + c.topic + " has message encoding '" +
                  c.message_encoding + "', not cdr (not a ROS 2 recording)");
    }
    if (!schemas.contains(c.schema_id)) {
      throw Error(path.string() + ": channel " + c.topic +
                  " has no schema (a ROS 2 type is needed)");
    }
    channels[c.id] = c;
  };
  v.on_message = [&](const McapMessage& m) {
    const McapChannel& c = channels.at(m.channel_id);
    on_message({c.topic, schemas.at(c.schema_id).name, m.log_time, m.data});
  };
  return read_mcap(path, v);
}

}  // namespace aploop::fleet
