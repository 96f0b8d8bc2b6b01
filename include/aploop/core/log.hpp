#pragma once
// Logging for library code: diagnostics a user can switch on (`--verbose`),
// never results (results go to stdout or files) and never errors (errors are
// exceptions, see error.hpp). Backed by spdlog (Debian's libspdlog-dev) in
// log.cpp; this header keeps spdlog out of every other translation unit.
// Messages are built only when their level is on:
//   APLOOP_LOG(debug, "tracker: " + std::to_string(n) + " tracks");

#include <string>
#include <string_view>

namespace aploop::log {

enum class Level { trace, debug, info, warn, error, off };

/// The current threshold (default warn: quiet unless something is off).
Level level();
void set_level(Level level);
/// "trace", "debug", "info", "warn", "error" or "off"; throws Error otherwise.
Level parse_level(std::string_view name);
[[nodiscard]] inline bool enabled(Level l) { return l >= level(); }

/// Writes one line "[aploop] [<level>] <message>" to stderr.
void write(Level level, std::string_view message);

}  // namespace aploop::log

#define APLOOP_LOG(lvl, message)                                  \
  do {                                                            \
    if (::aploop::log::enabled(::aploop::log::Level::lvl))        \
      ::aploop::log::write(::aploop::log::Level::lvl, (message)); \
  } while (false)
