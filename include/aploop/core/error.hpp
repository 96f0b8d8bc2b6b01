#pragma once
// One error policy for the whole toolkit (design.md, "Errors"):
// - bad input from a caller or a file throws aploop::Error with a one-line
//   message that names what and where ("<where>: <what>"); the CLI prints it
//   and exits 2;
// - a broken invariant of our own code (a bug) throws aploop::InternalError
//   through APLOOP_CHECK / APLOOP_DCHECK, with the source location; the CLI
//   says it is a bug and exits 3;
// - an expected miss (no plan, tracking lost) is a normal result, not an error.
// Library code never calls exit or abort.

#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace aploop {

/// Bad input (file, parameter, data). The message is one line, suitable for
/// printing as is: "<where>: <what>".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A bug in aploop: an internal invariant does not hold. The message names
/// the source file and line and the failed condition.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Throws Error(message) when `condition` is false. For input validation only.
/// The message is a literal or an existing string: nothing is built when the
/// condition holds.
inline void require(bool condition, const char* message) {
  if (!condition) [[unlikely]]
    throw Error(message);
}
inline void require(bool condition, const std::string& message) {
  if (!condition) [[unlikely]]
    throw Error(message);
}

/// Throws Error(make_message()) when `condition` is false; the message is only
/// built on failure, so this is free in hot loops:
///   require(t >= 0, [&] { return path + ": negative time " + std::to_string(t); });
template <class MakeMessage>
requires std::is_invocable_r_v<std::string, MakeMessage>
inline void require(bool condition, MakeMessage&& make_message) {
  if (!condition) [[unlikely]]
    throw Error(make_message());
}

namespace detail {
[[noreturn]] void fail_check(const char* file, int line, const char* condition);
[[noreturn]] void fail_check(const char* file, int line, const char* condition,
                             std::string_view detail);
}  // namespace detail

}  // namespace aploop

/// Checks an invariant of our own code in every build; throws InternalError
/// ("<file>:<line>: internal error: <cond> failed[: detail]") when it fails.
/// The optional second argument is a string built only on failure.
#define APLOOP_CHECK(condition, ...)                                                           \
  do {                                                                                         \
    if (!(condition)) [[unlikely]]                                                             \
      ::aploop::detail::fail_check(__FILE__, __LINE__, #condition __VA_OPT__(, ) __VA_ARGS__); \
  } while (false)

/// As APLOOP_CHECK, but compiled out in release builds (NDEBUG): for checks in
/// hot loops whose cost would show.
#ifdef NDEBUG
#define APLOOP_DCHECK(condition, ...) \
  do {                                \
  } while (false && (condition))
#else
#define APLOOP_DCHECK(condition, ...) APLOOP_CHECK(condition __VA_OPT__(, ) __VA_ARGS__)
#endif
