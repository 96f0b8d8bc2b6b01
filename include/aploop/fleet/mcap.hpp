#pragma once
// MCAP files (https://mcap.dev/spec, major version 0): the recording format
// of Foxglove, Lichtblick and rosbag2. Debian 12 has no MCAP library, so this
// is written to the published specification: records in chunks (optionally
// zstd-compressed), a Message Index after each chunk, and a summary section
// (schemas, channels, chunk indexes, statistics) with summary offsets, so
// readers that seek (Foxglove, `ros2 bag info`) find everything from the
// footer. Every CRC the spec defines is written and checked.
//
// The writer streams: memory holds one chunk, never the recording. The
// reader checks the structure as it goes and names the byte offset where a
// file breaks ("run.mcap: byte 5123: chunk CRC mismatch ...").

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::fleet {

struct McapSchema {
  std::uint16_t id = 0;  ///< 1.. (0 is "no schema" in the spec)
  std::string name;      ///< "geometry_msgs/msg/PoseStamped"
  std::string encoding;  ///< "ros2msg"
  std::vector<std::uint8_t> data;
  friend bool operator==(const McapSchema&, const McapSchema&) = default;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;             ///< "/flypi/pose"
  std::string message_encoding;  ///< "cdr"
  std::map<std::string, std::string> metadata;
  friend bool operator==(const McapChannel&, const McapChannel&) = default;
};

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< ns
  std::uint64_t publish_time = 0;  ///< ns
  std::span<const std::uint8_t> data;
};

enum class McapCompression { none, zstd };

struct McapWriterOptions {
  /// The profile of the Header record ("ros2": CDR messages, ros2msg schemas).
  std::string profile = "ros2";
  /// Uncompressed bytes of records after which a chunk is closed.
  std::size_t chunk_size = 1 << 20;
  McapCompression compression = McapCompression::zstd;
  [[nodiscard]] std::string validate(std::string_view owner = "mcap") const;
};

/// Writes one MCAP file. Schemas and channels are registered before the
/// messages that use them; close() writes the summary and the footer. A
/// writer destroyed without close() leaves a file without a footer, which
/// readers reject: write to a staged path (core output.hpp) and commit only
/// after close().
class McapWriter {
 public:
  McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema; returns its id. Registering the same name and
  /// encoding again returns the first id.
  std::uint16_t add_schema(std::string name, std::string encoding, std::vector<std::uint8_t> data);
  /// Registers a channel on `topic`; returns its id.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding,
                            std::map<std::string, std::string> metadata = {});
  /// Appends a message; log_time must not go backwards within a channel for
  /// a tidy index, but the format allows it and so does the writer.
  void write(const McapMessage& message);
  /// Flushes the last chunk, writes Data End, the summary and the footer.
  void close();

  [[nodiscard]] std::uint64_t message_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What the summary section says (what `mcap info` prints).
struct McapSummary {
  std::string profile, library;
  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  std::vector<std::string> compressions;  ///< one per chunk
};

/// Callbacks of a linear read, in file order.
struct McapVisitor {
  std::function<void(const McapSchema&)> on_schema;
  std::function<void(const McapChannel&)> on_channel;
  std::function<void(const McapMessage&)> on_message;
};

/// Reads the whole file front to back, checking the magic, record framing,
/// chunk and data-section CRCs, that every message's channel and every
/// channel's schema was defined before it, and that the footer and its
/// summary agree with the data. Returns the summary as found in the data
/// (the summary section, when present, must match it). Throws aploop::Error
/// naming the file and the byte offset where it broke.
McapSummary read_mcap(const std::filesystem::path& path, const McapVisitor& visitor = {});

/// The same on bytes in memory (`name` is used in messages): fuzzing and tests.
McapSummary read_mcap_bytes(std::span<const std::uint8_t> bytes, std::string_view name,
                            const McapVisitor& visitor = {});

}  // namespace aploop::fleet
