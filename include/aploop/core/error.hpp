#pragma once
// One error policy for the whole toolkit (design.md): bad input from a caller
// or a file throws aploop::Error with a one-line message that names what and
// where; bugs in our own code are assertions; expected misses are results.

#include <stdexcept>
#include <string>

namespace aploop {

/// Bad input (file, parameter, data). The message is one line, suitable for
/// printing as is: "<where>: <what>".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws Error(message) when `condition` is false. For input validation only.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

}  // namespace aploop
