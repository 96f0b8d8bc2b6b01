#include "aploop/fleet/mcap.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop::fleet {
namespace {

struct Seen {
  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::vector<std::tuple<std::uint16_t, std::uint32_t, std::uint64_t, std::vector<std::uint8_t>>>
      messages;
  McapVisitor visitor() {
    McapVisitor v;
    v.on_schema = [this](const McapSchema& s) { schemas.push_back(s); };
    v.on_channel = [this](const McapChannel& c) { channels.push_back(c); };
    v.on_message = [this](const McapMessage& m) {
      messages.emplace_back(m.channel_id, m.sequence, m.log_time,
                            std::vector<std::uint8_t>(m.data.begin(), m.data.end()));
    };
    return v;
  }
};

std::vector<std::uint8_t> payload(int i) {
  std::vector<std::uint8_t> p(static_cast<std::size_t>(10 + i % 50));
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i * 31 + k);
  return p;
}

// A recording of two channels on one schema and one on another, spread over
// several chunks by a small chunk size.
std::filesystem::path write_sample(const std::filesystem::path& dir, McapCompression compression,
                                   int messages = 300) {
  const auto path = dir / "run.mcap";
  McapWriterOptions o;
  o.compression = compression;
  o.chunk_size = 1024;
  McapWriter w(path, o);
  const auto pose = w.add_schema("geometry_msgs/msg/PoseStamped", "ros2msg", {'a', 'b'});
  const auto imu = w.add_schema("sensor_msgs/msg/Imu", "ros2msg", {'c'});
  EXPECT_EQ(w.add_schema("geometry_msgs/msg/PoseStamped", "ros2msg", {'a', 'b'}), pose);
  const auto c0 = w.add_channel(pose, "/flypi/pose", "cdr", {{"offered_qos_profiles", ""}});
  const auto c1 = w.add_channel(imu, "/flypi/imu", "cdr");
  const auto c2 = w.add_channel(pose, "/wheelpi/pose", "cdr");
  for (int i = 0; i < messages; ++i) {
    const auto data = payload(i);
    const std::uint16_t ch = i % 3 == 0 ? c0 : (i % 3 == 1 ? c1 : c2);
    w.write({ch, static_cast<std::uint32_t>(i), 1'000'000ull * static_cast<std::uint64_t>(i),
             1'000'000ull * static_cast<std::uint64_t>(i) + 5, data});
  }
  w.close();
  return path;
}

class McapRoundTrip : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapRoundTrip, ReadsBackEveryRecordInOrder) {
  const testing::TempDir dir("mcap");
  const auto path = write_sample(dir.path(), GetParam());
  Seen seen;
  const McapSummary s = read_mcap(path, seen.visitor());
  EXPECT_EQ(s.profile, "ros2");
  ASSERT_EQ(seen.schemas.size(), 2u);
  EXPECT_EQ(seen.schemas[0].name, "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(seen.schemas[0].data, (std::vector<std::uint8_t>{'a', 'b'}));
  ASSERT_EQ(seen.channels.size(), 3u);
  EXPECT_EQ(seen.channels[0].topic, "/flypi/pose");
  EXPECT_EQ(seen.channels[0].metadata.at("offered_qos_profiles"), "");
  EXPECT_EQ(seen.channels[2].schema_id, seen.schemas[0].id);
  ASSERT_EQ(seen.messages.size(), 300u);
  for (int i = 0; i < 300; ++i) {
    const auto& [ch, seq, t, data] = seen.messages[static_cast<std::size_t>(i)];
    EXPECT_EQ(ch, i % 3);
    EXPECT_EQ(seq, static_cast<std::uint32_t>(i));
    EXPECT_EQ(t, 1'000'000ull * static_cast<std::uint64_t>(i));
    EXPECT_EQ(data, payload(i));
  }
  EXPECT_EQ(s.message_count, 300u);
  EXPECT_GT(s.chunk_count, 5u);  // 1 KiB chunks of ~35-byte messages
  EXPECT_EQ(s.message_start_time, 0u);
  EXPECT_EQ(s.message_end_time, 299'000'000u);
  EXPECT_EQ(s.channel_message_counts.at(1), 100u);
  for (const std::string& c : s.compressions) {
    EXPECT_EQ(c, GetParam() == McapCompression::zstd ? "zstd" : "");
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(McapCompression::none, McapCompression::zstd));

TEST(Mcap, AnEmptyRecordingIsValid) {
  const testing::TempDir dir("mcap");
  const auto path = dir.path() / "empty.mcap";
  McapWriter w(path);
  w.close();
  const McapSummary s = read_mcap(path);
  EXPECT_EQ(s.message_count, 0u);
  EXPECT_EQ(s.chunk_count, 0u);
}

// Little-endian helpers to build the spec's example by hand, field by field.
struct Hand {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    le(s.size(), 4);
    b.insert(b.end(), s.begin(), s.end());
  }
  void magic() { b.insert(b.end(), {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'}); }
};

TEST(Mcap, ReadsTheSpecsSingleMessageExampleBuiltByHand) {
  // The spec's "Single Message" diagram: [Header][Schema A][Channel 1 (A)]
  // [Message on Channel 1][Footer], no chunks, no Data End, no summary.
  Hand h;
  h.magic();
  h.u8(0x01);
  h.le(4 + 4 + 4 + 3, 8);
  h.str("ros2");
  h.str("abc");
  h.u8(0x03);
  h.le(2 + 4 + 1 + 4 + 7 + 4 + 3, 8);
  h.le(1, 2);
  h.str("A");
  h.str("ros2msg");
  h.le(3, 4);
  h.b.insert(h.b.end(), {'x', 'y', 'z'});
  h.u8(0x04);
  h.le(2 + 2 + 4 + 2 + 4 + 3 + 4, 8);
  h.le(1, 2);
  h.le(1, 2);
  h.str("/t");
  h.str("cdr");
  h.le(0, 4);
  h.u8(0x05);
  h.le(2 + 4 + 8 + 8 + 5, 8);
  h.le(1, 2);
  h.le(7, 4);
  h.le(100, 8);
  h.le(99, 8);
  h.b.insert(h.b.end(), {1, 2, 3, 4, 5});
  h.u8(0x02);
  h.le(20, 8);
  h.le(0, 8);
  h.le(0, 8);
  h.le(0, 4);
  h.magic();
  Seen seen;
  const McapSummary s = read_mcap_bytes(h.b, "example", seen.visitor());
  EXPECT_EQ(s.profile, "ros2");
  EXPECT_EQ(s.library, "abc");
  ASSERT_EQ(seen.messages.size(), 1u);
  EXPECT_EQ(std::get<1>(seen.messages[0]), 7u);
  EXPECT_EQ(std::get<2>(seen.messages[0]), 100u);
  EXPECT_EQ(std::get<3>(seen.messages[0]), (std::vector<std::uint8_t>{1, 2, 3, 4, 5}));

  // The same file with the message's channel id changed to one never defined.
  std::vector<std::uint8_t> bad = h.b;
  const std::size_t message_at = bad.size() - 29 - 8 - 36;  // footer, magic, message record
  ASSERT_EQ(bad[message_at], 0x05);
  bad[message_at + 9] = 2;
  try {
    (void)read_mcap_bytes(bad, "bad.mcap", {});
    FAIL() << "accepted a message on an undefined channel";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.mcap: byte " + std::to_string(message_at)),
              std::string::npos)
        << e.what();
  }
}

TEST(Mcap, EveryTruncationIsRejectedWithAnError) {
  const testing::TempDir dir("mcap");
  const auto bytes = read_binary_file(write_sample(dir.path(), McapCompression::zstd, 30));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_THROW((void)read_mcap_bytes({bytes.data(), n}, "cut", {}), Error) << n << " bytes";
  }
}

TEST(Mcap, CorruptionIsFoundByTheCrcsOrTheStructure) {
  const testing::TempDir dir("mcap");
  for (const McapCompression c : {McapCompression::none, McapCompression::zstd}) {
    const auto bytes = read_binary_file(write_sample(dir.path(), c, 60));
    std::mt19937 rng(7);
    int rejected = 0;
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<std::uint8_t> b = bytes;
      const std::size_t at = rng() % b.size();
      b[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      try {
        (void)read_mcap_bytes(b, "flip", {});
      } catch (const Error&) {
        ++rejected;
      }
    }
    // Every byte is covered by a CRC (data section, summary) or is framing,
    // so every single-bit flip is found.
    EXPECT_EQ(rejected, 400) << (c == McapCompression::zstd ? "zstd" : "none");
  }
}

// A chunk that claims gigabytes but holds a few hundred bytes is refused
// for what it holds; the reader never allocates what the size field claims.
TEST(Mcap, AChunkClaimingGigabytesIsRefusedWithoutAllocatingThem) {
  const testing::TempDir dir("mcap");
  auto bytes = read_binary_file(write_sample(dir.path(), McapCompression::zstd, 10));
  // magic, then the Header record (opcode, length, content), then the chunk.
  std::uint64_t header = 0;
  for (int i = 0; i < 8; ++i) header |= std::uint64_t{bytes[9 + i]} << (8 * i);
  const std::size_t chunk = 8 + 9 + header;
  ASSERT_EQ(bytes[chunk], 0x06);
  const std::size_t size_field = chunk + 9 + 16;  // after start and end times
  const std::uint64_t claim = std::uint64_t{3} << 30;
  for (int i = 0; i < 8; ++i) bytes[size_field + i] = static_cast<std::uint8_t>(claim >> (8 * i));
  try {
    (void)read_mcap_bytes(bytes, "bomb.mcap", {});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("it claims 3221225472"), std::string::npos) << e.what();
  }
}

TEST(Mcap, ChecksItsOptions) {
  McapWriterOptions o;
  o.chunk_size = 10;
  EXPECT_NE(o.validate(), "");
  const testing::TempDir dir("mcap");
  EXPECT_THROW(McapWriter(dir.path() / "x.mcap", o), Error);
  EXPECT_THROW((void)read_mcap(dir.path() / "missing.mcap"), Error);
}

}  // namespace
}  // namespace aploop::fleet
