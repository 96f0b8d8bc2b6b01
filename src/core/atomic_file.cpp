#include "aploop/core/atomic_file.hpp"

#include <fstream>
#include <random>

#include "aploop/core/error.hpp"

namespace aploop {
namespace fs = std::filesystem;

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(target.string() + ": output directory '" + dir.string() + "' does not exist");
  }
  std::random_device rd;
  const fs::path tmp = dir / ("." + target.stem().string() + ".tmp" +
                              std::to_string(rd() % 1000000) + target.extension().string());
  try {
    write(tmp);
    if (!fs::exists(tmp, ec)) throw Error(target.string() + ": writer produced no file");
    fs::rename(tmp, target, ec);
    if (ec) throw Error(target.string() + ": cannot move output into place: " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void write_text_atomically(const fs::path& target, const std::string& text) {
  write_atomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(target.string() + ": write failed");
  });
}

}  // namespace aploop
