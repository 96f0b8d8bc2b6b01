#include "aploop/core/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>

#include "aploop/core/error.hpp"

namespace aploop::log {
namespace {

std::atomic<Level> g_level{Level::warn};

spdlog::logger& logger() {
  // stderr, unsynchronised colour-free sink behind spdlog's own mutex: stdout
  // stays clean for data, and CI logs get plain text.
  static const auto instance = [] {
    auto l = std::make_shared<spdlog::logger>("aploop",
                                              std::make_shared<spdlog::sinks::stderr_sink_mt>());
    l->set_pattern("[aploop] [%l] %v");
    l->set_level(spdlog::level::trace);  // our own threshold filters first
    return l;
  }();
  return *instance;
}

spdlog::level::level_enum to_spdlog(Level l) {
  switch (l) {
    case Level::trace:
      return spdlog::level::trace;
    case Level::debug:
      return spdlog::level::debug;
    case Level::info:
      return spdlog::level::info;
    case Level::warn:
      return spdlog::level::warn;
    case Level::error:
      return spdlog::level::err;
    case Level::off:
      return spdlog::level::off;
  }
  return spdlog::level::off;
}

}  // namespace

Level level() { return g_level.load(std::memory_order_relaxed); }
void set_level(Level l) { g_level.store(l, std::memory_order_relaxed); }

Level parse_level(std::string_view name) {
  if (name == "trace") return Level::trace;
  if (name == "debug") return Level::debug;
  if (name == "info") return Level::info;
  if (name == "warn") return Level::warn;
  if (name == "error") return Level::error;
  if (name == "off") return Level::off;
  throw Error("log level '" + std::string(name) +
              "': must be trace, debug, info, warn, error or off");
}

void write(Level l, std::string_view message) {
  if (l == Level::off) return;
  logger().log(to_spdlog(l), "{}", message);
}

}  // namespace aploop::log
