#include "aploop/core/data_dir.hpp"

#include <cstdlib>
#include <system_error>

#include "aploop/core/error.hpp"

// Set for this file only by src/core/CMakeLists.txt: the source tree's data/.
#ifndef APLOOP_SOURCE_DATA_DIR
#define APLOOP_SOURCE_DATA_DIR ""
#endif

namespace aploop {
namespace fs = std::filesystem;

namespace {
bool is_folder(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}
}  // namespace

fs::path program_path() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : p;
}

fs::path find_data_dir(const char* env, const fs::path& program, const fs::path& source_data) {
  if (env != nullptr && *env != '\0') return fs::path(env);
  std::string looked;
  if (!program.empty()) {
    // <prefix>/bin/<program> -> <prefix>/share/aploop/data; a command with
    // a program of its own (<prefix>/libexec/aploop/<program>) one level up.
    fs::path prefix = program.parent_path().parent_path();
    if (program.parent_path().filename() == "aploop" && prefix.filename() == "libexec")
      prefix = prefix.parent_path();
    fs::path installed = prefix / "share" / "aploop" / "data";
    if (is_folder(installed)) return installed;
    looked += installed.string() + ", ";
  }
  if (is_folder(source_data)) return source_data;
  looked += source_data.empty() ? std::string("no source tree") : source_data.string();
  throw Error("aploop data folder not found (looked in " + looked +
              "): set APLOOP_DATA_DIR to the folder holding sec/ontology.json");
}

fs::path data_dir() {
  return find_data_dir(std::getenv("APLOOP_DATA_DIR"), program_path(), APLOOP_SOURCE_DATA_DIR);
}

}  // namespace aploop
