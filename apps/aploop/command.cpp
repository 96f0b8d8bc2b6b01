#include "command.hpp"

#include <map>

namespace aploop::cli {
namespace {
std::map<std::string, Setup>& registry() {
  static std::map<std::string, Setup> commands;  // function-local: no init-order issue
  return commands;
}
}  // namespace

bool register_command(const std::string& name, Setup setup) {
  registry().emplace(name, std::move(setup));
  return true;
}

void setup_all(CLI::App& app, Context& ctx) {
  for (auto& [name, setup] : registry()) setup(app, ctx);
}

}  // namespace aploop::cli
