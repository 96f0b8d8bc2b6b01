#pragma once
// Command lines of the bench programs: CLI11, as in the aploop CLI, so each
// program has --help with an example in the footer, and a bad flag is one
// line on stderr with exit code 2 (the CLI's bad-input code).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>

namespace aploop::bench {

/// Parses argv into `app`. Returns the code main() should return now (0
/// after --help, 2 for a bad command line), or nullopt to go on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace aploop::bench
