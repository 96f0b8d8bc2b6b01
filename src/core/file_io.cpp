#include "aploop/core/file_io.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "aploop/core/error.hpp"

namespace aploop {
namespace fs = std::filesystem;

void require_regular_file(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw Error(path.string() + ": no such file");
  if (ec) throw Error(path.string() + ": cannot read (" + ec.message() + ")");
  if (fs::is_directory(status)) throw Error(path.string() + ": is a folder, not a file");
  if (!fs::is_regular_file(status)) throw Error(path.string() + ": not a regular file");
}

namespace {
template <class Bytes>
Bytes read_all(const fs::path& path, std::size_t max_bytes) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot read (" + std::strerror(errno) + ")");
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw Error(path.string() + ": larger than " + std::to_string(max_bytes) + " bytes");
  }
  Bytes bytes;
  if (!ec) bytes.resize(size);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::size_t>(in.gcount()) != bytes.size()) {
    throw Error(path.string() + ": cannot read (file changed while reading)");
  }
  return bytes;
}
}  // namespace

std::string read_text_file(const fs::path& path, std::size_t max_bytes) {
  return read_all<std::string>(path, max_bytes);
}

std::vector<unsigned char> read_binary_file(const fs::path& path, std::size_t max_bytes) {
  return read_all<std::vector<unsigned char>>(path, max_bytes);
}

}  // namespace aploop
