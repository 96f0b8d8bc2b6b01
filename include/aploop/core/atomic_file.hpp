#pragma once
// Output files are written to a temporary file next to the target and renamed
// into place only when complete, so a failure never leaves a half-written or
// partial output behind (rename within a directory is atomic on POSIX).

#include <filesystem>
#include <functional>
#include <string>

namespace aploop {

/// Calls `write(tmp)` with a temporary path in the target's directory that
/// keeps the target's extension (so writers that dispatch on it, such as
/// cv::imwrite, still work), then renames it to `target`. If `write` throws or
/// leaves no file, the temporary is removed and the error is rethrown; the
/// target is untouched.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Writes `text` to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace aploop
