#include "aploop/fleet/cdr.hpp"

#include <bit>
#include <cstring>

#include "aploop/core/error.hpp"

namespace aploop::fleet {

CdrWriter::CdrWriter() { bytes_ = {0x00, 0x01, 0x00, 0x00}; }

std::vector<std::uint8_t> CdrWriter::take() {
  const std::size_t pad = (4 - bytes_.size() % 4) % 4;
  bytes_.insert(bytes_.end(), pad, 0);
  bytes_[3] = static_cast<std::uint8_t>(pad);
  return std::move(bytes_);
}

void CdrWriter::align(std::size_t n) {
  // Alignment counts from the end of the encapsulation header.
  while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
}

void CdrWriter::put(std::uint64_t v, std::size_t n) {
  align(n);
  for (std::size_t i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void CdrWriter::f32(float v) { put(std::bit_cast<std::uint32_t>(v), 4); }
void CdrWriter::f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }

void CdrWriter::string(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size() + 1));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
  bytes_.push_back(0);
}

void CdrWriter::sequence_size(std::size_t n) {
  APLOOP_CHECK(n <= 0xffffffffu, "a CDR sequence holds at most 2^32-1 elements");
  u32(static_cast<std::uint32_t>(n));
}

void CdrWriter::octets(std::span<const std::uint8_t> data) {
  bytes_.insert(bytes_.end(), data.begin(), data.end());
}

CdrReader::CdrReader(std::span<const std::uint8_t> bytes, std::string what)
    : what_(std::move(what)) {
  if (bytes.size() < 4)
    throw Error(what_ + ": " + std::to_string(bytes.size()) + " bytes, no CDR header");
  if (bytes[0] != 0x00 || (bytes[1] != 0x00 && bytes[1] != 0x01)) {
    throw Error(what_ + ": encapsulation " + std::to_string(bytes[0]) + "," +
                std::to_string(bytes[1]) +
                " is not plain CDR (00 00 big-endian or 00 01 little-endian)");
  }
  big_endian_ = bytes[1] == 0x00;
  body_ = bytes.subspan(4);
}

void CdrReader::fail(std::string_view field, const std::string& why) const {
  throw Error(what_ + ": byte " + std::to_string(at_ + 4) + ", field " + std::string(field) + ": " +
              why);
}

void CdrReader::align(std::size_t n) {
  const std::size_t pad = (n - at_ % n) % n;
  at_ = std::min(at_ + pad, body_.size());
}

std::uint64_t CdrReader::get(std::size_t n, std::string_view field) {
  align(n);
  if (body_.size() - at_ < n) fail(field, "the sample ends early (truncated)");
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = big_endian_ ? n - 1 - i : i;
    v |= std::uint64_t{body_[at_ + k]} << (8 * i);
  }
  at_ += n;
  return v;
}

bool CdrReader::boolean(std::string_view field) {
  const std::uint8_t v = u8(field);
  if (v > 1) fail(field, "boolean byte " + std::to_string(v) + " is neither 0 nor 1");
  return v == 1;
}

float CdrReader::f32(std::string_view field) {
  return std::bit_cast<float>(static_cast<std::uint32_t>(get(4, field)));
}
double CdrReader::f64(std::string_view field) { return std::bit_cast<double>(get(8, field)); }

std::string CdrReader::string(std::string_view field) {
  const std::uint32_t n = u32(field);
  if (n == 0) fail(field, "string length 0 (CDR strings count their NUL)");
  if (n > body_.size() - at_) {
    fail(field, "string of " + std::to_string(n) + " bytes, " + std::to_string(body_.size() - at_) +
                    " left");
  }
  if (body_[at_ + n - 1] != 0) fail(field, "string is not NUL-terminated");
  std::string s(reinterpret_cast<const char*>(body_.data() + at_), n - 1);
  at_ += n;
  return s;
}

std::size_t CdrReader::sequence_size(std::string_view field, std::size_t min_element_bytes) {
  const std::uint32_t n = u32(field);
  if (min_element_bytes > 0 && n > (body_.size() - at_) / min_element_bytes) {
    fail(field, "sequence of " + std::to_string(n) + " elements cannot fit in the " +
                    std::to_string(body_.size() - at_) + " bytes left");
  }
  return n;
}

std::vector<std::uint8_t> CdrReader::octets(std::string_view field, std::size_t n) {
  if (n > body_.size() - at_) fail(field, "the sample ends early (truncated)");
  std::vector<std::uint8_t> v(body_.begin() + static_cast<std::ptrdiff_t>(at_),
                              body_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
  at_ += n;
  return v;
}

void CdrReader::finish() const {
  // Serializers may pad the sample to a multiple of 4 (rmw does).
  if (body_.size() - at_ > 3) {
    throw Error(what_ + ": " + std::to_string(body_.size() - at_) +
                " bytes left after the last field");
  }
}

}  // namespace aploop::fleet
