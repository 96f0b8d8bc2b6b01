#include "aploop/core/error.hpp"

#include <string>

namespace aploop::detail {
namespace {
// __FILE__ is an absolute build path; keep it from the source tree's root on
// so messages are the same on every machine.
std::string_view relative_source(std::string_view file) {
  for (const std::string_view root : {"/src/", "/include/", "/apps/", "/bench/"}) {
    const auto at = file.rfind(root);
    if (at != std::string_view::npos) return file.substr(at + 1);
  }
  return file;
}
}  // namespace

void fail_check(const char* file, int line, const char* condition) {
  fail_check(file, line, condition, {});
}

void fail_check(const char* file, int line, const char* condition, std::string_view detail) {
  std::string message(relative_source(file));
  message += ":" + std::to_string(line) + ": internal error: " + condition + " failed";
  if (!detail.empty()) message.append(": ").append(detail);
  throw InternalError(message);
}

}  // namespace aploop::detail
