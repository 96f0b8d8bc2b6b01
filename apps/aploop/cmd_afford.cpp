// aploop afford: the affordance table of all actions for a main object.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "aploop/core/error.hpp"
#include "aploop/sec/affordance.hpp"
#include "aploop/sec/scene_json.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_afford {
namespace {

struct AffordArgs {
  std::string scene, main, primary, secondary, data;
  bool json = false;
  bool primitives = false;
};

std::size_t object(const sec::Scene& s, const std::string& name, const std::string& role,
                   const std::string& file) {
  const auto i = s.find(name);
  require(i.has_value(), file + ": " + role + " '" + name + "': no such object in the scene");
  require(s.present(*i), file + ": " + role + " '" + name + "' is absent (A) in the scene");
  return *i;
}

void run(const AffordArgs& a) {
  const auto ontology = sec::Ontology::load(a.data.empty() ? sec::Ontology::default_dir()
                                                           : std::filesystem::path(a.data));
  const auto scene = sec::load_scene(a.scene);
  const auto main = object(scene, a.main, "--main", a.scene);
  std::optional<std::size_t> primary, secondary;
  if (!a.primary.empty()) primary = object(scene, a.primary, "--primary", a.scene);
  if (!a.secondary.empty()) secondary = object(scene, a.secondary, "--secondary", a.scene);
  require(primary != main && secondary != main, "main and another role are the same object");
  const auto rows = sec::afford_all(scene, ontology, main, primary, secondary);
  if (a.json) {
    nlohmann::json doc;
    doc["format"] = "aploop.affordance/1";
    doc["main"] = a.main;
    doc["actions"] = nlohmann::json::array();
    for (const auto& r : rows) {
      nlohmann::json j;
      j["number"] = r.action->number;
      j["action"] = r.action->name;
      j["verdict"] = sec::to_string(r.verdict);
      if (r.verdict == sec::AffordanceRow::Verdict::kNotAllowed) j["layer"] = r.layer;
      if (!r.reason.empty()) j["reason"] = r.reason;
      if (!r.candidates.empty()) j["with"] = r.candidates;
      if (!r.primitives.empty()) j["primitives"] = r.primitives;
      doc["actions"].push_back(j);
    }
    std::cout << doc.dump(2) << "\n";
    return;
  }
  static const char* kLayer[] = {"roles", "SEC layer", "topology layer"};
  std::cout << a.scene << ": affordance for main '" << a.main << "'"
            << (primary ? ", primary '" + a.primary + "'" : "")
            << (secondary ? ", secondary '" + a.secondary + "'" : "") << "\n";
  for (const auto& r : rows) {
    char head[64];
    std::snprintf(head, sizeof head, "%2d %-26s ", r.action->number, r.action->name.c_str());
    std::cout << head << sec::to_string(r.verdict);
    if (r.verdict == sec::AffordanceRow::Verdict::kNotAllowed) {
      std::cout << " [" << kLayer[r.layer] << "] " << r.reason;
    } else {
      if (!r.candidates.empty()) {
        std::cout << " with:";
        for (std::size_t k = 0; k < r.candidates.size(); ++k)
          std::cout << (k ? ", " : " ") << r.candidates[k];
      }
      if (!r.reason.empty()) std::cout << " (" << r.reason << ")";
    }
    std::cout << "\n";
    if (a.primitives) {
      for (const auto& p : r.primitives) std::cout << "      " << p << "\n";
    }
  }
}

void setup(CLI::App& app, Context&) {
  auto args = std::make_shared<AffordArgs>();
  auto* cmd = app.add_subcommand(
      "afford", "Affordance table: which of the actions the scene allows for a main object");
  cmd->add_option("scene", args->scene, "Scene file (aploop.scene/1 JSON)")->required();
  cmd->add_option("--main", args->main, "Main object (as named in the scene)")->required();
  cmd->add_option("--primary", args->primary, "Primary object (main separates from it)");
  cmd->add_option("--secondary", args->secondary, "Secondary object (main joins it)");
  cmd->add_flag("--primitives", args->primitives, "Also print the movement primitives (layer 3)");
  cmd->add_flag("--json", args->json, "Print aploop.affordance/1 JSON");
  cmd->add_option("--data", args->data, "Ontology directory (default: the shipped data/sec)");
  cmd->footer(
      "Verdicts: allowed, not allowed [failing layer: roles, SEC layer or topology layer, with "
      "the\n"
      "subgraph], needs high-level knowledge. Actions that need a second object not given list\n"
      "the objects that work.\n"
      "Example:\n"
      "  aploop afford data/scenarios/scenario2.json --main \"cutting board\" --primitives");
  cmd->callback([args]() { run(*args); });
}

}  // namespace

APLOOP_COMMAND("afford", setup);

}  // namespace aploop::cli::cmd_afford
