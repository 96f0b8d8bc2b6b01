#pragma once
// Reading whole files, with the same checks and one-line errors everywhere:
// "<path>: no such file", "<path>: is a folder, not a file", "<path>: cannot
// read (<reason>)", "<path>: larger than <limit> bytes".

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace aploop {

/// Default size limit of a text input (scenes, calibrations, trajectories):
/// far above any real file, low enough that a wrong path (a disk image, a
/// video) is refused instead of filling memory.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{1} << 30;

/// The whole file as bytes; throws Error naming the path.
std::string read_text_file(const std::filesystem::path& path,
                           std::size_t max_bytes = kMaxTextFileBytes);

/// The whole file as raw bytes (images, binary PLY); throws Error naming the path.
std::vector<unsigned char> read_binary_file(const std::filesystem::path& path,
                                            std::size_t max_bytes = kMaxTextFileBytes);

/// Throws Error unless `path` names an existing regular file (or a link to one).
void require_regular_file(const std::filesystem::path& path);

}  // namespace aploop
