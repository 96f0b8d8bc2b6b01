#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <memory>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/fleet/mcap.hpp"
#include "mcap_format.hpp"

namespace aploop::fleet {
namespace {

// Bounds-checked little-endian reads inside one record; errors name the file
// and the absolute byte offset of the field that does not fit.
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> bytes, std::uint64_t file_offset, std::string_view name)
      : bytes_(bytes), base_(file_offset), name_(name) {}

  [[nodiscard]] std::uint64_t offset() const { return base_ + at_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - at_; }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }

  std::uint8_t u8(std::string_view what) { return static_cast<std::uint8_t>(le(1, what)); }
  std::uint16_t u16(std::string_view what) { return static_cast<std::uint16_t>(le(2, what)); }
  std::uint32_t u32(std::string_view what) { return static_cast<std::uint32_t>(le(4, what)); }
  std::uint64_t u64(std::string_view what) { return le(8, what); }
  std::span<const std::uint8_t> bytes(std::uint64_t n, std::string_view what) {
    need(n, what);
    auto s = bytes_.subspan(at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string str(std::string_view what) {
    const std::uint32_t n = u32(what);
    auto s = bytes(n, what);
    return {s.begin(), s.end()};
  }
  /// A uint32-byte-length-prefixed group (array or map) as its own cursor.
  Cursor group(std::string_view what) {
    const std::uint32_t n = u32(what);
    const std::uint64_t start = offset();
    return {bytes(n, what), start, name_};
  }
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw Error(std::string(name_) + ": byte " + std::to_string(at) + ": " + what);
  }

 private:
  void need(std::uint64_t n, std::string_view what) const {
    if (n > remaining()) {
      fail(offset(), std::string(what) + " needs " + std::to_string(n) + " bytes, the record has " +
                         std::to_string(remaining()) + " left");
    }
  }
  std::uint64_t le(std::size_t n, std::string_view what) {
    need(n, what);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{bytes_[at_ + i]} << (8 * i);
    at_ += n;
    return v;
  }
  std::span<const std::uint8_t> bytes_;
  std::uint64_t base_;
  std::size_t at_ = 0;
  std::string_view name_;
};

struct Record {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;  // of the opcode, in the cursor's numbering
  std::uint64_t length = 0;  // opcode + length field + content
  std::span<const std::uint8_t> content;
};

// The next framed record of `c` (a section or a chunk's records).
Record next_record(Cursor& c) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::uint64_t at = c.offset();
  const std::uint8_t op = c.u8("record opcode");
  const std::uint64_t n = c.u64("record length");
  if (n > c.remaining()) {
    c.fail(at, std::string("record 0x") + kHex[op >> 4] + kHex[op & 15] + " of " +
                   std::to_string(n) + " bytes runs past the end of its section (" +
                   std::to_string(c.remaining()) + " bytes left)");
  }
  return {op, at, 9 + n, c.bytes(n, "record")};
}

class Reader {
 public:
  Reader(std::span<const std::uint8_t> file, std::string_view name, const McapVisitor& visitor)
      : file_(file), name_(name), visitor_(visitor) {}

  McapSummary read() {
    if (file_.size() < 2 * sizeof(mcap::kMagic) + mcap::kFooterAndMagic - sizeof(mcap::kMagic)) {
      fail(0, "too short for an MCAP file (" + std::to_string(file_.size()) + " bytes)");
    }
    if (!std::equal(std::begin(mcap::kMagic), std::end(mcap::kMagic), file_.begin())) {
      fail(0, "not an MCAP file (the magic bytes \\x89MCAP0\\r\\n are missing)");
    }
    if (!std::equal(std::begin(mcap::kMagic), std::end(mcap::kMagic), file_.end() - 8)) {
      fail(file_.size() - 8,
           "the trailing magic is missing: the file is truncated or was not closed");
    }
    const std::uint64_t footer_at = file_.size() - mcap::kFooterAndMagic;
    Cursor body(file_.subspan(8, footer_at - 8), 8, name_);
    read_header(body);
    read_data(body);
    read_summary(body);
    read_footer(footer_at);
    return summary_;
  }

 private:
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw Error(std::string(name_) + ": byte " + std::to_string(at) + ": " + what);
  }
  Cursor named(const Record& r) const { return {r.content, r.offset + 9, name_}; }

  void read_header(Cursor& body) {
    const Record r = next_record(body);
    if (r.op != mcap::kHeader) fail(r.offset, "the first record is not a Header");
    Cursor c = named(r);
    summary_.profile = c.str("header profile");
    summary_.library = c.str("header library");
  }

  void read_data(Cursor& body) {
    while (true) {
      // The spec requires Data End, but its own examples (and early writers)
      // end the data at the footer: accept that, without a data CRC.
      if (body.done()) {
        data_end_ = body.offset();
        return;
      }
      const std::uint64_t at = body.offset();
      const Record r = next_record(body);
      Cursor c = named(r);
      switch (r.op) {
        case mcap::kSchema:
          on_schema(c, r.offset);
          break;
        case mcap::kChannel:
          on_channel(c, r.offset);
          break;
        case mcap::kMessage:
          on_message(c, r.offset);
          break;
        case mcap::kChunk:
          on_chunk(c, r.offset);
          break;
        case mcap::kDataEnd: {
          const std::uint32_t crc = c.u32("data end CRC");
          const std::uint32_t actual = mcap::crc32(0, file_.subspan(0, at));
          if (crc != 0 && crc != actual) {
            fail(r.offset, "data section CRC mismatch (stored " + std::to_string(crc) +
                               ", computed " + std::to_string(actual) + "): the data is corrupt");
          }
          data_end_ = body.offset();
          return;
        }
        case mcap::kHeader:
        case mcap::kFooter:
          fail(r.offset, "a Header or Footer record inside the data section");
        default:
          break;  // message indexes, attachments, metadata, extensions
      }
    }
  }

  void on_schema(Cursor& c, std::uint64_t at) {
    McapSchema s;
    s.id = c.u16("schema id");
    s.name = c.str("schema name");
    s.encoding = c.str("schema encoding");
    const std::uint32_t n = c.u32("schema data length");
    auto data = c.bytes(n, "schema data");
    s.data.assign(data.begin(), data.end());
    if (s.id == 0) return;  // invalid by the spec: readers ignore it
    if (!first_definition(schemas_, s, at, "schema")) return;
    schemas_[s.id] = s;
    summary_.schemas.push_back(s);
    if (visitor_.on_schema) visitor_.on_schema(s);
  }

  // Schemas and channels may be repeated (in chunks, in the summary), but
  // every repetition must be identical. True when `v` is new.
  template <class T>
  bool first_definition(const std::map<std::uint16_t, T>& known, const T& v, std::uint64_t at,
                        const char* kind) const {
    const auto it = known.find(v.id);
    if (it == known.end()) return true;
    if (it->second != v)
      fail(at, std::string(kind) + " " + std::to_string(v.id) + " is defined twice, differently");
    return false;
  }

  McapChannel parse_channel(Cursor& c) const {
    McapChannel ch;
    ch.id = c.u16("channel id");
    ch.schema_id = c.u16("channel schema id");
    ch.topic = c.str("channel topic");
    ch.message_encoding = c.str("channel message encoding");
    Cursor m = c.group("channel metadata");
    while (!m.done()) {
      std::string key = m.str("metadata key");
      ch.metadata[std::move(key)] = m.str("metadata value");
    }
    return ch;
  }

  void on_channel(Cursor& c, std::uint64_t at) {
    McapChannel ch = parse_channel(c);
    if (ch.schema_id != 0 && !schemas_.contains(ch.schema_id)) {
      fail(at, "channel " + std::to_string(ch.id) + " (" + ch.topic + ") names schema " +
                   std::to_string(ch.schema_id) + ", which is not defined before it");
    }
    if (!first_definition(channels_, ch, at, "channel")) return;
    channels_[ch.id] = ch;
    summary_.channels.push_back(ch);
    if (visitor_.on_channel) visitor_.on_channel(ch);
  }

  void on_message(Cursor& c, std::uint64_t at) {
    McapMessage m;
    m.channel_id = c.u16("message channel id");
    m.sequence = c.u32("message sequence");
    m.log_time = c.u64("message log time");
    m.publish_time = c.u64("message publish time");
    m.data = c.bytes(c.remaining(), "message data");
    if (!channels_.contains(m.channel_id)) {
      fail(at, "message on channel " + std::to_string(m.channel_id) +
                   ", which is not defined before it");
    }
    if (summary_.message_count == 0)
      summary_.message_start_time = summary_.message_end_time = m.log_time;
    summary_.message_start_time = std::min(summary_.message_start_time, m.log_time);
    summary_.message_end_time = std::max(summary_.message_end_time, m.log_time);
    ++summary_.message_count;
    ++summary_.channel_message_counts[m.channel_id];
    if (visitor_.on_message) visitor_.on_message(m);
  }

  void on_chunk(Cursor& c, std::uint64_t at) {
    c.u64("chunk start time");
    c.u64("chunk end time");
    const std::uint64_t uncompressed_size = c.u64("chunk uncompressed size");
    const std::uint32_t crc = c.u32("chunk CRC");
    const std::string compression = c.str("chunk compression");
    const std::uint64_t n = c.u64("chunk records length");
    const std::uint64_t records_at = c.offset();
    auto records = c.bytes(n, "chunk records");
    std::vector<std::uint8_t> inflated;
    if (compression == "zstd") {
      // Inflate in steps, growing the buffer only as zstd actually produces
      // bytes: a corrupt size (or a frame claiming gigabytes) then costs what
      // the data really holds, never the claim.
      if (uncompressed_size > std::uint64_t{1} << 32) fail(at, "chunk claims more than 4 GiB");
      const std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> z(ZSTD_createDStream(),
                                                                         &ZSTD_freeDStream);
      if (!z) throw InternalError("zstd: cannot create a decompression stream");
      ZSTD_inBuffer in{records.data(), records.size(), 0};
      std::size_t produced = 0;
      while (true) {
        const std::size_t step = std::max<std::size_t>(ZSTD_DStreamOutSize(), produced);
        const std::size_t room =
            std::min<std::uint64_t>(step, uncompressed_size - produced + 1);  // +1 finds overruns
        inflated.resize(produced + room);
        ZSTD_outBuffer out{inflated.data() + produced, room, 0};
        const std::size_t rc = ZSTD_decompressStream(z.get(), &out, &in);
        if (ZSTD_isError(rc)) {
          fail(records_at,
               std::string("chunk does not decompress (zstd: ") + ZSTD_getErrorName(rc) + ")");
        }
        produced += out.pos;
        if (produced > uncompressed_size)
          fail(at, "chunk inflates to more than the " + std::to_string(uncompressed_size) +
                       " bytes it claims");
        if (rc == 0 && in.pos == in.size) break;  // the last frame is complete
        if (out.pos == 0 && in.pos == in.size) {
          fail(records_at, "chunk does not decompress (zstd: the data ends inside the frame)");
        }
      }
      if (in.pos != in.size || produced != uncompressed_size) {
        fail(at, "chunk inflates to " + std::to_string(produced) + " bytes, it claims " +
                     std::to_string(uncompressed_size));
      }
      inflated.resize(produced);
      records = inflated;
    } else if (!compression.empty()) {
      fail(at, "chunk compression '" + compression + "' is not supported (only zstd and none)");
    } else if (uncompressed_size != n) {
      fail(at, "uncompressed chunk of " + std::to_string(n) + " bytes says it has " +
                   std::to_string(uncompressed_size));
    }
    if (crc != 0 && mcap::crc32(0, records) != crc)
      fail(at, "chunk CRC mismatch: the chunk is corrupt");
    chunk_offsets_.insert(at);
    ++summary_.chunk_count;
    summary_.compressions.push_back(compression);
    // Offsets inside a chunk count from the start of its uncompressed records.
    const std::string inner_name =
        std::string(name_) + ": chunk at byte " + std::to_string(at) + ", uncompressed records";
    Cursor inner(records, 0, inner_name);
    while (!inner.done()) {
      const Record r = next_record(inner);
      Cursor rc(r.content, r.offset + 9, inner_name);
      switch (r.op) {
        case mcap::kSchema:
          on_schema(rc, at);
          break;
        case mcap::kChannel:
          on_channel(rc, at);
          break;
        case mcap::kMessage:
          on_message(rc, at);
          break;
        default:
          inner.fail(r.offset,
                     "record opcode " + std::to_string(r.op) + " is not allowed inside a chunk");
      }
    }
  }

  void read_summary(Cursor& body) {
    summary_start_ = body.offset();
    bool statistics_seen = false;
    while (!body.done()) {
      const Record r = next_record(body);
      Cursor c = named(r);
      switch (r.op) {
        case mcap::kSchema: {
          const std::uint16_t id = c.u16("schema id");
          if (id != 0 && !schemas_.contains(id)) {
            fail(r.offset,
                 "summary lists schema " + std::to_string(id) + ", which the data never defines");
          }
          break;
        }
        case mcap::kChannel: {
          const McapChannel ch = parse_channel(c);
          auto it = channels_.find(ch.id);
          if (it == channels_.end() || it->second.topic != ch.topic ||
              it->second.schema_id != ch.schema_id) {
            fail(r.offset, "summary channel " + std::to_string(ch.id) + " differs from the data's");
          }
          break;
        }
        case mcap::kChunkIndex: {
          c.u64("chunk index start time");
          c.u64("chunk index end time");
          const std::uint64_t offset = c.u64("chunk index offset");
          if (!chunk_offsets_.contains(offset)) {
            fail(r.offset, "chunk index points at byte " + std::to_string(offset) +
                               ", where no chunk starts");
          }
          break;
        }
        case mcap::kStatistics: {
          statistics_seen = true;
          const std::uint64_t count = c.u64("statistics message count");
          if (count != summary_.message_count) {
            fail(r.offset, "statistics count " + std::to_string(count) +
                               " messages, the data holds " +
                               std::to_string(summary_.message_count));
          }
          break;
        }
        case mcap::kHeader:
        case mcap::kFooter:
        case mcap::kMessage:
        case mcap::kChunk:
          fail(r.offset, "a data record inside the summary section");
        default:
          break;  // summary offsets, attachment and metadata indexes
      }
    }
    (void)statistics_seen;
  }

  void read_footer(std::uint64_t footer_at) {
    Cursor c(file_.subspan(footer_at, mcap::kFooterAndMagic - 8), footer_at, name_);
    if (c.u8("footer opcode") != mcap::kFooter) fail(footer_at, "the last record is not a Footer");
    if (c.u64("footer length") != mcap::kFooterContent)
      fail(footer_at, "the footer has the wrong length");
    const std::uint64_t summary_start = c.u64("footer summary start");
    c.u64("footer summary offset start");
    const std::uint32_t crc = c.u32("footer summary CRC");
    const bool has_summary = summary_start_ < footer_at;
    if (has_summary && summary_start != summary_start_) {
      fail(footer_at, "the footer says the summary starts at byte " +
                          std::to_string(summary_start) + ", it starts at " +
                          std::to_string(summary_start_));
    }
    if (crc != 0 && has_summary) {
      const std::uint32_t actual =
          mcap::crc32(0, file_.subspan(summary_start_, footer_at + 1 + 8 + 16 - summary_start_));
      if (actual != crc) fail(footer_at, "summary CRC mismatch: the summary or footer is corrupt");
    }
    (void)data_end_;
  }

  std::span<const std::uint8_t> file_;
  std::string_view name_;
  const McapVisitor& visitor_;
  McapSummary summary_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::set<std::uint64_t> chunk_offsets_;
  std::uint64_t data_end_ = 0, summary_start_ = 0;
};

// A read-only mapping of a whole file (recordings can be larger than memory).
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw Error(path.string() + ": cannot open the file");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw Error(path.string() + ": not a regular file");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p == MAP_FAILED) {
        ::close(fd_);
        throw Error(path.string() + ": cannot map the file");
      }
      data_ = static_cast<const std::uint8_t*>(p);
    }
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
    ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  int fd_ = -1;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

McapSummary read_mcap_bytes(std::span<const std::uint8_t> bytes, std::string_view name,
                            const McapVisitor& visitor) {
  return Reader(bytes, name, visitor).read();
}

McapSummary read_mcap(const std::filesystem::path& path, const McapVisitor& visitor) {
  const MappedFile file(path);
  const std::string name = path.string();
  return read_mcap_bytes(file.bytes(), name, visitor);
}

}  // namespace aploop::fleet
