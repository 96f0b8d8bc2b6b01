#pragma once
// CDR as ROS 2 puts it on the wire and in rosbag2/MCAP files: plain CDR
// (XCDR version 1), little-endian, behind the 4-byte encapsulation header
// 00 01 00 00 (CDR_LE). Primitives are aligned to their size (8 at most)
// counted from the first byte after the header; strings are a uint32 length
// that includes the terminating NUL, then the bytes and the NUL; sequences
// are a uint32 element count, then the elements; fixed arrays are the
// elements alone (OMG DDS-XTypes 1.3, 7.4.3 "Plain CDR"). A sample ends padded
// to 4 bytes, the pad count in the low bits of the encapsulation options.
//
// The reader checks every length against what is left, so a truncated or
// malformed sample is an aploop::Error naming the field and the offset, never
// a read past the buffer or a huge allocation.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::fleet {

class CdrWriter {
 public:
  CdrWriter();
  /// The sample, padded to a multiple of 4 bytes with the padding count in
  /// the encapsulation options (XTypes 1.3, 7.6.3.1.2), as Cyclone DDS sends it.
  std::vector<std::uint8_t> take();

  void boolean(bool v) { u8(v ? 1 : 0); }
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void i8(std::int8_t v) { u8(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v) { put(v, 2); }
  void i16(std::int16_t v) { put(static_cast<std::uint16_t>(v), 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void i32(std::int32_t v) { put(static_cast<std::uint32_t>(v), 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void i64(std::int64_t v) { put(static_cast<std::uint64_t>(v), 8); }
  void f32(float v);
  void f64(double v);
  void string(std::string_view s);
  /// A sequence's element count (the elements follow).
  void sequence_size(std::size_t n);
  /// uint8[] / byte[] content after its count, in one copy.
  void octets(std::span<const std::uint8_t> data);

 private:
  void align(std::size_t n);
  void put(std::uint64_t v, std::size_t n);
  std::vector<std::uint8_t> bytes_;
};

class CdrReader {
 public:
  /// `what` names the sample in errors ("sensor_msgs/msg/Imu on /flypi/imu").
  CdrReader(std::span<const std::uint8_t> bytes, std::string what);

  bool boolean(std::string_view field);
  std::uint8_t u8(std::string_view field) { return static_cast<std::uint8_t>(get(1, field)); }
  std::int8_t i8(std::string_view field) { return static_cast<std::int8_t>(get(1, field)); }
  std::uint16_t u16(std::string_view field) { return static_cast<std::uint16_t>(get(2, field)); }
  std::int16_t i16(std::string_view field) { return static_cast<std::int16_t>(get(2, field)); }
  std::uint32_t u32(std::string_view field) { return static_cast<std::uint32_t>(get(4, field)); }
  std::int32_t i32(std::string_view field) { return static_cast<std::int32_t>(get(4, field)); }
  std::uint64_t u64(std::string_view field) { return get(8, field); }
  std::int64_t i64(std::string_view field) { return static_cast<std::int64_t>(get(8, field)); }
  float f32(std::string_view field);
  double f64(std::string_view field);
  std::string string(std::string_view field);
  /// A sequence's element count, checked against the bytes left assuming
  /// each element takes at least `min_element_bytes`.
  std::size_t sequence_size(std::string_view field, std::size_t min_element_bytes);
  std::vector<std::uint8_t> octets(std::string_view field, std::size_t n);
  /// Throws unless every byte was used (up to the final padding of 3).
  void finish() const;

 private:
  void align(std::size_t n);
  std::uint64_t get(std::size_t n, std::string_view field);
  [[noreturn]] void fail(std::string_view field, const std::string& why) const;
  std::span<const std::uint8_t> body_;
  std::size_t at_ = 0;
  bool big_endian_ = false;
  std::string what_;
};

}  // namespace aploop::fleet
