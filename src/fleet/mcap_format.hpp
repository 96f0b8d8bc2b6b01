#pragma once
// The byte level of MCAP (private to the writer and reader): opcodes, the
// little-endian primitive types, CRC32 (zlib's, the one the spec names).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::fleet::mcap {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Footer content: summary_start, summary_offset_start, summary_crc.
inline constexpr std::size_t kFooterContent = 8 + 8 + 4;
/// Footer record (opcode + length + content) plus the trailing magic.
inline constexpr std::size_t kFooterAndMagic = 1 + 8 + kFooterContent + sizeof(kMagic);

/// CRC32 (ISO-HDLC, as zlib) continued from `crc`.
std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes);

/// Appends little-endian primitives to a byte buffer.
class Bytes {
 public:
  std::vector<std::uint8_t> data;
  void u8(std::uint8_t v) { data.push_back(v); }
  void u16(std::uint16_t v) { le(v); }
  void u32(std::uint32_t v) { le(v); }
  void u64(std::uint64_t v) { le(v); }
  void raw(std::span<const std::uint8_t> b) { data.insert(data.end(), b.begin(), b.end()); }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    data.insert(data.end(), s.begin(), s.end());
  }
  /// Starts a record; returns the position of its length field for end_record.
  std::size_t begin_record(std::uint8_t op) {
    u8(op);
    const std::size_t at = data.size();
    u64(0);
    return at;
  }
  void end_record(std::size_t length_at) {
    put(length_at, static_cast<std::uint64_t>(data.size() - length_at - 8), 8);
  }
  /// Starts a uint32 byte-length prefix (arrays, maps); end with end_prefix32.
  std::size_t begin_prefix32() {
    const std::size_t at = data.size();
    u32(0);
    return at;
  }
  void end_prefix32(std::size_t at) {
    put(at, static_cast<std::uint64_t>(data.size() - at - 4), 4);
  }

 private:
  void put(std::size_t at, std::uint64_t v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) data[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  template <class T>
  void le(T v) {
    std::uint8_t b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<std::uint8_t>(v >> (8 * i));
    data.insert(data.end(), b, b + sizeof(T));
  }
};

}  // namespace aploop::fleet::mcap
