#include <zstd.h>

#include <fstream>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/fleet/mcap.hpp"
#include "mcap_format.hpp"

namespace aploop::fleet {
namespace {

constexpr const char* kLibrary = "aploop fleet mcap writer";

struct ChunkIndexEntry {
  std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  std::uint64_t index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

void put_schema(mcap::Bytes& b, const McapSchema& s) {
  const std::size_t r = b.begin_record(mcap::kSchema);
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.u32(static_cast<std::uint32_t>(s.data.size()));
  b.raw(s.data);
  b.end_record(r);
}

void put_channel(mcap::Bytes& b, const McapChannel& c) {
  const std::size_t r = b.begin_record(mcap::kChannel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  const std::size_t m = b.begin_prefix32();
  for (const auto& [key, value] : c.metadata) {
    b.str(key);
    b.str(value);
  }
  b.end_prefix32(m);
  b.end_record(r);
}

}  // namespace

std::string McapWriterOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(chunk_size >= 1024 && chunk_size <= (std::size_t{1} << 30), "chunk_size", chunk_size,
          "in [1 KiB, 1 GiB]");
  v.check(profile.size() < 256, "profile", profile, "shorter than 256 bytes");
  return v.message();
}

struct McapWriter::Impl {
  std::filesystem::path path;
  McapWriterOptions options;
  std::ofstream out;
  std::uint64_t position = 0;  // bytes written to the file
  std::uint32_t crc = 0;       // running CRC of the current section
  bool closed = false;

  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::vector<ChunkIndexEntry> chunk_indexes;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  std::uint64_t message_count = 0, start_time = 0, end_time = 0;

  // The open chunk: its records, time range and message index per channel.
  mcap::Bytes chunk;
  std::uint64_t chunk_start = 0, chunk_end = 0;
  bool chunk_has_messages = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index;

  void emit(std::span<const std::uint8_t> bytes) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw Error(path.string() + ": write failed (disk full?)");
    crc = mcap::crc32(crc, bytes);
    position += bytes.size();
  }

  void flush_chunk() {
    if (chunk.data.empty()) return;
    ChunkIndexEntry entry;
    entry.start_time = chunk_has_messages ? chunk_start : 0;
    entry.end_time = chunk_has_messages ? chunk_end : 0;
    entry.uncompressed_size = chunk.data.size();
    const std::uint32_t records_crc = mcap::crc32(0, chunk.data);

    std::vector<std::uint8_t> compressed;
    std::span<const std::uint8_t> records = chunk.data;
    if (options.compression == McapCompression::zstd) {
      compressed.resize(ZSTD_compressBound(chunk.data.size()));
      const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk.data.data(),
                                          chunk.data.size(), 3);
      if (ZSTD_isError(n)) throw InternalError(std::string("zstd: ") + ZSTD_getErrorName(n));
      compressed.resize(n);
      records = compressed;
      entry.compression = "zstd";
    }
    entry.compressed_size = records.size();

    mcap::Bytes b;
    const std::size_t r = b.begin_record(mcap::kChunk);
    b.u64(entry.start_time);
    b.u64(entry.end_time);
    b.u64(entry.uncompressed_size);
    b.u32(records_crc);
    b.str(entry.compression);
    b.u64(records.size());
    b.raw(records);
    b.end_record(r);
    entry.offset = position;
    entry.length = b.data.size();
    emit(b.data);

    const std::uint64_t index_start = position;
    for (const auto& [channel, rows] : chunk_index) {
      mcap::Bytes m;
      const std::size_t mr = m.begin_record(mcap::kMessageIndex);
      m.u16(channel);
      m.u32(static_cast<std::uint32_t>(rows.size() * 16));
      for (const auto& [time, offset] : rows) {
        m.u64(time);
        m.u64(offset);
      }
      m.end_record(mr);
      entry.index_offsets[channel] = position;
      emit(m.data);
    }
    entry.index_length = position - index_start;
    chunk_indexes.push_back(std::move(entry));
    chunk.data.clear();
    chunk_index.clear();
    chunk_has_messages = false;
  }
};

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  require_valid(options.validate());
  impl_->path = path;
  impl_->options = std::move(options);
  impl_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw Error(path.string() + ": cannot create the file");
  impl_->emit(mcap::kMagic);
  mcap::Bytes b;
  const std::size_t r = b.begin_record(mcap::kHeader);
  b.str(impl_->options.profile);
  b.str(kLibrary);
  b.end_record(r);
  impl_->emit(b.data);
}

McapWriter::~McapWriter() = default;

std::uint16_t McapWriter::add_schema(std::string name, std::string encoding,
                                     std::vector<std::uint8_t> data) {
  Impl& w = *impl_;
  APLOOP_CHECK(!w.closed);
  for (const McapSchema& s : w.schemas) {
    if (s.name == name && s.encoding == encoding) return s.id;
  }
  if (w.schemas.size() >= 65535) throw Error(w.path.string() + ": more than 65535 schemas");
  McapSchema s{static_cast<std::uint16_t>(w.schemas.size() + 1), std::move(name),
               std::move(encoding), std::move(data)};
  // Schemas and channels go into the chunk before the first message that
  // uses them, so a reader of one chunk can decode it (the spec allows both).
  put_schema(w.chunk, s);
  w.schemas.push_back(std::move(s));
  return w.schemas.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string topic,
                                      std::string message_encoding,
                                      std::map<std::string, std::string> metadata) {
  Impl& w = *impl_;
  APLOOP_CHECK(!w.closed);
  APLOOP_CHECK(schema_id <= w.schemas.size(),
               "schema id " + std::to_string(schema_id) + " was never added");
  if (w.channels.size() >= 65535) throw Error(w.path.string() + ": more than 65535 channels");
  McapChannel c{static_cast<std::uint16_t>(w.channels.size()), schema_id, std::move(topic),
                std::move(message_encoding), std::move(metadata)};
  put_channel(w.chunk, c);
  w.channels.push_back(std::move(c));
  return w.channels.back().id;
}

void McapWriter::write(const McapMessage& message) {
  Impl& w = *impl_;
  APLOOP_CHECK(!w.closed);
  APLOOP_CHECK(message.channel_id < w.channels.size(),
               "channel id " + std::to_string(message.channel_id) + " was never added");
  const std::uint64_t offset = w.chunk.data.size();
  const std::size_t r = w.chunk.begin_record(mcap::kMessage);
  w.chunk.u16(message.channel_id);
  w.chunk.u32(message.sequence);
  w.chunk.u64(message.log_time);
  w.chunk.u64(message.publish_time);
  w.chunk.raw(message.data);
  w.chunk.end_record(r);
  w.chunk_index[message.channel_id].emplace_back(message.log_time, offset);
  if (!w.chunk_has_messages) {
    w.chunk_start = w.chunk_end = message.log_time;
    w.chunk_has_messages = true;
  }
  w.chunk_start = std::min(w.chunk_start, message.log_time);
  w.chunk_end = std::max(w.chunk_end, message.log_time);
  if (w.message_count == 0) w.start_time = w.end_time = message.log_time;
  w.start_time = std::min(w.start_time, message.log_time);
  w.end_time = std::max(w.end_time, message.log_time);
  ++w.message_count;
  ++w.channel_counts[message.channel_id];
  if (w.chunk.data.size() >= w.options.chunk_size) w.flush_chunk();
}

std::uint64_t McapWriter::message_count() const { return impl_->message_count; }

void McapWriter::close() {
  Impl& w = *impl_;
  if (w.closed) return;
  w.flush_chunk();
  {
    // The data-section CRC covers every byte from the leading magic up to
    // Data End (as the spec's conformance writer computes it).
    mcap::Bytes b;
    const std::size_t r = b.begin_record(mcap::kDataEnd);
    b.u32(w.crc);
    b.end_record(r);
    w.emit(b.data);
  }

  // Summary: groups by opcode, each group's place in a Summary Offset.
  w.crc = 0;
  const std::uint64_t summary_start = w.position;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const mcap::Bytes& b) {
    if (b.data.empty()) return;
    groups.emplace_back(op, w.position, b.data.size());
    w.emit(b.data);
  };
  mcap::Bytes schemas, channels, chunk_indexes, statistics;
  for (const McapSchema& s : w.schemas) put_schema(schemas, s);
  for (const McapChannel& c : w.channels) put_channel(channels, c);
  for (const ChunkIndexEntry& e : w.chunk_indexes) {
    const std::size_t r = chunk_indexes.begin_record(mcap::kChunkIndex);
    chunk_indexes.u64(e.start_time);
    chunk_indexes.u64(e.end_time);
    chunk_indexes.u64(e.offset);
    chunk_indexes.u64(e.length);
    const std::size_t m = chunk_indexes.begin_prefix32();
    for (const auto& [channel, offset] : e.index_offsets) {
      chunk_indexes.u16(channel);
      chunk_indexes.u64(offset);
    }
    chunk_indexes.end_prefix32(m);
    chunk_indexes.u64(e.index_length);
    chunk_indexes.str(e.compression);
    chunk_indexes.u64(e.compressed_size);
    chunk_indexes.u64(e.uncompressed_size);
    chunk_indexes.end_record(r);
  }
  {
    const std::size_t r = statistics.begin_record(mcap::kStatistics);
    statistics.u64(w.message_count);
    statistics.u16(static_cast<std::uint16_t>(w.schemas.size()));
    statistics.u32(static_cast<std::uint32_t>(w.channels.size()));
    statistics.u32(0);  // attachments
    statistics.u32(0);  // metadata
    statistics.u32(static_cast<std::uint32_t>(w.chunk_indexes.size()));
    statistics.u64(w.start_time);
    statistics.u64(w.end_time);
    const std::size_t m = statistics.begin_prefix32();
    for (const auto& [channel, count] : w.channel_counts) {
      statistics.u16(channel);
      statistics.u64(count);
    }
    statistics.end_prefix32(m);
    statistics.end_record(r);
  }
  group(mcap::kSchema, schemas);
  group(mcap::kChannel, channels);
  group(mcap::kChunkIndex, chunk_indexes);
  group(mcap::kStatistics, statistics);

  const std::uint64_t summary_offset_start = w.position;
  mcap::Bytes offsets;
  for (const auto& [op, start, length] : groups) {
    const std::size_t r = offsets.begin_record(mcap::kSummaryOffset);
    offsets.u8(op);
    offsets.u64(start);
    offsets.u64(length);
    offsets.end_record(r);
  }
  w.emit(offsets.data);

  // The summary CRC runs from the summary start through the footer's
  // summary_offset_start field.
  mcap::Bytes footer;
  footer.u8(mcap::kFooter);
  footer.u64(mcap::kFooterContent);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  const std::uint32_t summary_crc = mcap::crc32(w.crc, footer.data);
  footer.u32(summary_crc);
  footer.raw(mcap::kMagic);
  w.emit(footer.data);
  w.out.flush();
  w.out.close();
  if (w.out.fail()) throw Error(w.path.string() + ": write failed (disk full?)");
  w.closed = true;
}

}  // namespace aploop::fleet
