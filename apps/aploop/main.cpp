// aploop: one CLI, a subcommand per job. Errors are one line on stderr and
// exit code 2; see command.hpp for the codes.
#include <exception>
#include <iostream>

#include "aploop/core/error.hpp"
#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "aploop - the robot action-perception loop toolkit: denoise sensor data (EPF),\n"
      "localise with an omnidirectional camera (EVO), plan manipulation (SEC).",
      "aploop"};
  app.require_subcommand(1);
  app.footer("Run 'aploop <command> --help' for a command's options and an example.");
  aploop::cli::Context ctx;
  aploop::cli::setup_all(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "aploop: error: " << e.what() << "\n";
    return aploop::cli::kExitBadInput;
  } catch (const aploop::Error& e) {
    std::cerr << "aploop: error: " << e.what() << "\n";
    return aploop::cli::kExitBadInput;
  } catch (const std::exception& e) {
    // Third-party exceptions (OpenCV, JSON) still get one line and code 2.
    std::cerr << "aploop: error: " << e.what() << "\n";
    return aploop::cli::kExitBadInput;
  }
  return ctx.exit_code;
}
