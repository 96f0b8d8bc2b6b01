#pragma once
// Subcommand registry of the aploop CLI. Each subcommand lives in its own
// cmd_<name>.cpp and registers itself with APLOOP_COMMAND, so adding a
// command never touches main.cpp. The CLI only parses, wires modules and
// prints; algorithms live in the libraries.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace aploop::cli {

/// Exit codes of every subcommand (docs/cli.md, "Exit codes"):
/// - 0 success;
/// - 1 an expected negative result (no plan within the limits, too few poses
///   matched in time): the output says why;
/// - 2 bad input or usage: aploop::Error or a CLI11 parse error, printed as
///   one line "aploop: error: <where>: <what>"; nothing is written;
/// - 3 an internal error: aploop::InternalError (a failed APLOOP_CHECK) or
///   any other exception that no parser turned into aploop::Error, printed as
///   one line "aploop: internal error (a bug, please report it): <what>".
/// Callbacks therefore catch third-party exceptions caused by bad input
/// (JSON, OpenCV, std::filesystem, number parsing) where they call the
/// library, and rethrow them as aploop::Error naming the input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitNegative = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternal = 3;

struct Context {
  int exit_code = kExitOk;  ///< A subcommand may set kExitNegative.
  /// The command line as main() received it: a command with a program of
  /// its own is run with it unchanged (forward.cpp).
  char** argv = nullptr;
};

/// Adds the subcommand(s) to `app`; callbacks throw aploop::Error on bad input.
using Setup = std::function<void(CLI::App& app, Context& ctx)>;

/// Registers a subcommand setup; sorted by `name` for a stable --help.
bool register_command(const std::string& name, Setup setup);

/// Calls every registered setup on `app`.
void setup_all(CLI::App& app, Context& ctx);

}  // namespace aploop::cli

#define APLOOP_CLI_CONCAT_(a, b) a##b
#define APLOOP_CLI_CONCAT(a, b) APLOOP_CLI_CONCAT_(a, b)
/// Registers `setup_fn` (void(CLI::App&, Context&)) under `name` at start-up.
#define APLOOP_COMMAND(name, setup_fn)                                    \
  static const bool APLOOP_CLI_CONCAT(aploop_cmd_registered_, __LINE__) = \
      ::aploop::cli::register_command(name, setup_fn)
