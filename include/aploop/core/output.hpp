#pragma once
// Every writer of aploop goes through here (design.md, "Outputs"): outputs are
// staged beside their target and moved into place only when complete, so a
// failure leaves nothing behind; and no writer ever deletes or replaces what
// the user did not name.
//
// An output folder is refused when it resolves (symbolic links and `..`
// followed) to `/`, the home folder, the current folder or one of its
// ancestors, or an input or one of an input's ancestors. An existing folder
// is replaced only with `overwrite` and only when aploop wrote it (it holds
// the marker file kOutputMarker) or it is empty; any other folder is refused
// with a message that says so. An output file is refused when it is an input
// or an existing folder.

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace aploop {

/// The file that marks a folder as written by aploop (and so replaceable).
inline constexpr const char* kOutputMarker = ".aploop-output";

/// What a job reads and whether it may replace its earlier output.
struct OutputRules {
  std::vector<std::filesystem::path> inputs;  ///< Files and folders the job reads.
  bool overwrite = false;                     ///< Replace an existing aploop output.
};

/// Throws Error (naming `out`) unless `out` may be written as a folder under
/// `rules` (see the header comment). Writers call it before any work starts.
void check_output_folder(const std::filesystem::path& out, const OutputRules& rules);

/// Throws Error unless `out` may be written as a file: not empty, not an
/// existing folder, not one of the inputs.
void check_output_file(const std::filesystem::path& out, const OutputRules& rules);

/// A folder output: everything is written into path(), a hidden sibling of
/// the target, and commit() moves it into place (replacing an earlier aploop
/// output atomically: the old folder is removed only once the new one is
/// there). Without commit(), the destructor removes the staging folder and
/// any parent folders the constructor created.
class StagedFolder {
 public:
  /// Checks `target` (check_output_folder) and creates the staging folder.
  StagedFolder(const std::filesystem::path& target, const OutputRules& rules);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write.
  [[nodiscard]] const std::filesystem::path& path() const { return staging_; }
  /// The folder that commit() creates or replaces.
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  /// Writes the marker and moves the staged folder into place.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  std::vector<std::filesystem::path> created_parents_;
  OutputRules rules_;
  bool committed_ = false;
};

/// A set of output files committed together: stage(target) returns a
/// temporary path beside `target` with its extension (so writers that
/// dispatch on it, such as cv::imwrite, still work); commit() renames every
/// staged file into place. Without commit(), the destructor removes them, so
/// a job that fails after its first file leaves none.
class StagedFiles {
 public:
  explicit StagedFiles(OutputRules rules = {}) : rules_(std::move(rules)) {}
  ~StagedFiles();
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;

  /// Checks `target` (check_output_file) and returns the path to write it to.
  std::filesystem::path stage(const std::filesystem::path& target);
  /// Moves every staged file into place; throws Error if one is missing.
  void commit();

 private:
  struct Entry {
    std::filesystem::path target, tmp;
  };
  std::vector<Entry> entries_;
  OutputRules rules_;
  bool committed_ = false;
};

/// Calls `write(tmp)` with a staged path for `target` and commits it: the
/// target is written completely or not at all. `rules` guards the inputs.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write,
                      const OutputRules& rules = {});

/// Writes `text` to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text,
                           const OutputRules& rules = {});

}  // namespace aploop
