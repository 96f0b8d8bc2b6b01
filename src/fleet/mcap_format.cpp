#include "mcap_format.hpp"

#include <zlib.h>

namespace aploop::fleet::mcap {

std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  // zlib takes uInt lengths: feed large spans in pieces.
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    crc = static_cast<std::uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(n)));
    bytes = bytes.subspan(n);
  }
  return crc;
}

}  // namespace aploop::fleet::mcap
