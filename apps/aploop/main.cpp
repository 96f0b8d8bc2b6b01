// aploop: one CLI, a subcommand per job. Bad input is one line on stderr and
// exit code 2; a bug of ours (or any exception nobody expected) is one line
// that says so, and exit code 3. See command.hpp for the codes.
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "command.hpp"

namespace {

// An exception text as one line: a third-party message can hold newlines,
// and the promise to the user is one line per error.
std::string one_line(std::string_view what) {
  std::string s;
  s.reserve(what.size());
  for (const char c : what) {
    if (c == '\n' || c == '\r') {
      if (!s.empty() && s.back() != ' ') s += ' ';
    } else {
      s += c;
    }
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int bad_input(std::string_view what) {
  std::cerr << "aploop: error: " << one_line(what) << "\n";
  return aploop::cli::kExitBadInput;
}

int internal_error(std::string_view what) {
  std::cerr << "aploop: internal error (a bug, please report it): " << one_line(what) << "\n";
  return aploop::cli::kExitInternal;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aploop - the robot action-perception loop toolkit: denoise sensor data (EPF),\n"
      "localise with an omnidirectional camera (EVO), plan manipulation (SEC).",
      "aploop"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 an expected negative result (no plan, too few matches),\n"
      "2 bad input or usage, 3 an internal error (a bug).\n"
      "Run 'aploop <command> --help' for a command's options and an example.");
  // Global flags, before or after the subcommand (fallthrough). CLI11 runs
  // option callbacks during parsing and subcommand callbacks after it, so the
  // level is set before any work starts.
  app.fallthrough();
  app.add_flag_callback(
      "--verbose,-v", [] { aploop::log::set_level(aploop::log::Level::debug); },
      "Print debug diagnostics on stderr (same as --log-level debug)");
  app.add_option_function<std::string>(
         "--log-level",
         [](const std::string& name) { aploop::log::set_level(aploop::log::parse_level(name)); },
         "Diagnostics threshold: trace, debug, info, warn (default), error or off")
      ->type_name("LEVEL");
  aploop::cli::Context ctx;
  ctx.argv = argv;
  aploop::cli::setup_all(app, ctx);
  // Asked by the build (forwarded_commands.cmake) of a command's own program:
  // the subcommands it runs, so that `aploop` can list and run them.
  if (argc == 2 && std::string_view(argv[1]) == "--aploop-list-commands") {
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      std::cout << sub->get_name() << '\t' << sub->get_description() << '\n';
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return bad_input(e.what());
  } catch (const aploop::Error& e) {
    return bad_input(e.what());
  } catch (const aploop::InternalError& e) {
    return internal_error(e.what());
  } catch (const std::exception& e) {
    // Parsers and loaders turn third-party exceptions caused by bad input
    // into aploop::Error naming the input; anything else reaching here is a
    // case we did not foresee, so it is reported as ours to fix.
    return internal_error(e.what());
  } catch (...) {
    return internal_error("an exception that is not a std::exception");
  }
  return ctx.exit_code;
}
