// The commands with a program of their own. Commands whose modules load PCL,
// FCL or MuJoCo (perceive, cones, execute) are built as
// libexec/aploop/aploop-<file>: those libraries double the start-up of every
// process that loads them (about 0.2 s of CPU of the 0.43 s `aploop --help`
// took, 70 % of it the dynamic loader), and most calls of `aploop` never use
// them. `aploop` lists them in its help and, when one is asked for, replaces
// itself with the command's program, passing the command line unchanged (so
// exit codes, signals and the process id stay those of the command).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "aploop/core/data_dir.hpp"
#include "aploop/core/error.hpp"
#include "command.hpp"

// Set by apps/aploop/CMakeLists.txt: the folder of the commands' programs,
// relative to the folder of `aploop` (the same in a build tree and installed).
#ifndef APLOOP_CLI_LIBEXEC_FROM_BIN
#define APLOOP_CLI_LIBEXEC_FROM_BIN "../libexec/aploop"
#endif

namespace aploop::cli::cmd_forward {
namespace {

struct Forwarded {
  const char* name;
  const char* program;
  const char* description;
};

// Written at build time by forwarded_commands.cmake from each program's
// --aploop-list-commands, so names and descriptions are the programs' own.
const std::vector<Forwarded>& forwarded() {
  static const std::vector<Forwarded> list = {
#include "forwarded_commands.inc"
  };
  return list;
}

void run_program(const Forwarded& f, char** argv) {
  const std::filesystem::path path =
      program_path().parent_path() / APLOOP_CLI_LIBEXEC_FROM_BIN / f.program;
  std::cout.flush();
  std::fflush(nullptr);
  ::execv(path.c_str(), argv);
  const int err = errno;
  throw Error(path.string() + ": cannot run the program of 'aploop " + f.name +
              "': " + std::strerror(err));
}

const bool registered = [] {
  for (const Forwarded& f : forwarded()) {
    register_command(f.name, [&f](CLI::App& app, Context& ctx) {
      CLI::App* sub = app.add_subcommand(f.name, f.description);
      // Everything after the name, --help included, is the program's to parse.
      sub->prefix_command();
      sub->set_help_flag();
      sub->fallthrough(false);  // not even the global --help
      sub->callback([&f, &ctx] { run_program(f, ctx.argv); });
    });
  }
  return true;
}();

}  // namespace
}  // namespace aploop::cli::cmd_forward
