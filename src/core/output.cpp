#include "aploop/core/output.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "aploop/core/error.hpp"

namespace aploop {
namespace fs = std::filesystem;

namespace {

// The absolute, link-free form of `p`; parts that do not exist yet are kept
// lexically normalised ("out/" and "out" are the same folder).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  fs::path r = fs::weakly_canonical(abs, ec);
  if (ec) r = abs.lexically_normal();
  // weakly_canonical keeps a trailing separator of a non-existing tail.
  if (!r.has_filename() && r.has_parent_path() && r != r.root_path()) r = r.parent_path();
  return r;
}

// True when `a` is `b` or one of b's ancestors (both resolved).
bool is_same_or_ancestor(const fs::path& a, const fs::path& b) {
  auto ai = a.begin(), bi = b.begin();
  for (; ai != a.end(); ++ai, ++bi) {
    if (bi == b.end() || *ai != *bi) return false;
  }
  return true;
}

std::string unique_suffix() {
  static std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
}

bool is_empty_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::is_empty(p, ec);
}

}  // namespace

void check_output_folder(const fs::path& out, const OutputRules& rules) {
  require(!out.empty(), "output folder: the path is empty");
  const std::string name = out.string();
  const fs::path r = resolved(out);
  require(r != r.root_path(), [&] { return name + ": refusing to write into the root folder"; });
  std::error_code ec;
  const fs::path cwd = resolved(fs::current_path(ec));
  require(!is_same_or_ancestor(r, cwd),
          [&] { return name + ": refusing to write the current folder or one of its ancestors"; });
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    require(r != resolved(home), [&] { return name + ": refusing to write the home folder"; });
  }
  for (const fs::path& input : rules.inputs) {
    if (input.empty()) continue;
    require(!is_same_or_ancestor(r, resolved(input)), [&] {
      return name + ": is the input " + input.string() + " or holds it; choose another output";
    });
  }
  const auto status = fs::symlink_status(out, ec);
  if (status.type() == fs::file_type::not_found || !fs::exists(status)) return;
  require(fs::is_directory(fs::status(out, ec)),
          [&] { return name + ": exists and is not a folder"; });
  if (is_empty_folder(out)) return;
  require(rules.overwrite, [&] { return name + ": exists (use --overwrite to replace it)"; });
  require(fs::exists(out / kOutputMarker, ec), [&] {
    return name + ": not a folder aploop wrote (no " + kOutputMarker +
           " marker); refusing to replace it, remove it yourself or choose another output";
  });
}

void check_output_file(const fs::path& out, const OutputRules& rules) {
  require(!out.empty(), "output file: the path is empty");
  const std::string name = out.string();
  std::error_code ec;
  require(!fs::is_directory(out, ec), [&] { return name + ": is a folder, not a file"; });
  require(out.has_filename() && out.filename() != "." && out.filename() != "..",
          [&] { return name + ": does not name a file"; });
  const fs::path r = resolved(out);
  for (const fs::path& input : rules.inputs) {
    if (input.empty()) continue;
    require(r != resolved(input), [&] {
      return name + ": is also an input; refusing to overwrite it, choose another output";
    });
  }
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  require(fs::is_directory(dir, ec),
          [&] { return name + ": output folder '" + dir.string() + "' does not exist"; });
}

// ------------------------------------------------------------- folders ---

StagedFolder::StagedFolder(const fs::path& target, const OutputRules& rules) : rules_(rules) {
  check_output_folder(target, rules);
  target_ = target.lexically_normal();
  if (!target_.has_filename() && target_.has_parent_path()) target_ = target_.parent_path();
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  // Create missing parents ourselves so they can be removed again on failure.
  std::vector<fs::path> missing;
  for (fs::path p = parent; !p.empty() && !fs::exists(p); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  // Reverse iterators, not std::views::reverse: clang 14 with libstdc++ 12
  // (the fuzz preset) cannot compile the view.
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    const fs::path& p = *it;
    std::error_code ec;
    fs::create_directory(p, ec);
    require(!ec, [&] { return p.string() + ": cannot create folder (" + ec.message() + ")"; });
    created_parents_.push_back(p);
  }
  staging_ = parent / ("." + target_.filename().string() + ".aploop-staging-" + unique_suffix());
  std::error_code ec;
  fs::create_directory(staging_, ec);
  require(!ec, [&] { return target.string() + ": cannot create output (" + ec.message() + ")"; });
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) {
    if (is_empty_folder(*it)) fs::remove(*it, ec);
  }
}

void StagedFolder::commit() {
  APLOOP_CHECK(!committed_, "StagedFolder committed twice");
  // The target may have appeared while the job ran: check it again.
  check_output_folder(target_, rules_);
  write_text_atomically(staging_ / kOutputMarker,
                        "This folder was written by aploop. `--overwrite` replaces only "
                        "folders that hold this file.\n");
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_, ec)) {
    old = target_.parent_path() /
          ("." + target_.filename().string() + ".aploop-old-" + unique_suffix());
    if (target_.parent_path().empty()) old = old.filename();
    fs::rename(target_, old, ec);
    require(!ec, [&] { return target_.string() + ": cannot replace (" + ec.message() + ")"; });
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code ignored;
    if (!old.empty()) fs::rename(old, target_, ignored);
    throw Error(target_.string() + ": cannot move output into place (" + ec.message() + ")");
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

// --------------------------------------------------------------- files ---

StagedFiles::~StagedFiles() {
  if (committed_) return;
  std::error_code ec;
  for (const Entry& e : entries_) fs::remove(e.tmp, ec);
}

fs::path StagedFiles::stage(const fs::path& target) {
  check_output_file(target, rules_);
  for (const Entry& e : entries_) {
    require(resolved(e.target) != resolved(target),
            [&] { return target.string() + ": named twice as an output"; });
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path();
  fs::path tmp = dir / ("." + target.stem().string() + ".aploop-tmp-" + unique_suffix() +
                        target.extension().string());
  entries_.push_back({target, tmp});
  return tmp;
}

void StagedFiles::commit() {
  APLOOP_CHECK(!committed_, "StagedFiles committed twice");
  std::error_code ec;
  for (const Entry& e : entries_) {
    require(fs::exists(e.tmp, ec), [&] { return e.target.string() + ": writer produced no file"; });
  }
  for (const Entry& e : entries_) {
    fs::rename(e.tmp, e.target, ec);
    require(!ec, [&] {
      return e.target.string() + ": cannot move output into place (" + ec.message() + ")";
    });
  }
  committed_ = true;
}

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write,
                      const OutputRules& rules) {
  StagedFiles files(rules);
  write(files.stage(target));
  files.commit();
}

void write_text_atomically(const fs::path& target, const std::string& text,
                           const OutputRules& rules) {
  write_atomically(
      target,
      [&](const fs::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        require(static_cast<bool>(out), [&] { return target.string() + ": write failed"; });
      },
      rules);
}

}  // namespace aploop
