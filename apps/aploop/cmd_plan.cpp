// aploop plan: SEC planning from a scene file to a target action (docs/sec.md).
#include <iostream>
#include <memory>

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sec/pddl.hpp"
#include "aploop/sec/plan_format.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/task.hpp"
#include "command.hpp"

namespace aploop::cli {
namespace {

struct PlanArgs {
  std::string scene, action, main, primary, secondary, rules, recipe, data, output, pddl_dir;
  int max_length = 6;
  std::size_t max_plans = 20;
  std::size_t max_expansions = 200'000;
  bool all = false;
  bool json = false;
};

void run(const PlanArgs& a, Context& ctx) {
  const sec::Ontology ontology = sec::Ontology::load(
      a.data.empty() ? sec::Ontology::default_dir() : std::filesystem::path(a.data));
  const sec::Scene scene = sec::load_scene(a.scene);
  std::unique_ptr<sec::RuleSet> rules;
  if (!a.rules.empty())
    rules = std::make_unique<sec::RuleSet>(sec::RuleSet::load(a.rules, ontology));
  std::vector<sec::Target> targets;
  if (!a.recipe.empty()) {
    require(rules != nullptr, "--recipe needs --rules FILE (recipes live in the rules file)");
    require(a.action.empty() && a.main.empty(),
            "--recipe replaces --action/--main; give one of them");
    require(rules->has_recipe(a.recipe), a.rules + ": unknown recipe '" + a.recipe + "'");
    targets = rules->expand_recipe(a.recipe);
  } else {
    require(!a.action.empty(), "--action is required (or --recipe NAME with --rules FILE)");
    require(!a.main.empty(), "--main is required");
    targets.push_back({a.action, a.main, a.primary, a.secondary});
  }
  sec::PlannerOptions o;
  o.max_length = a.max_length;
  o.all = a.all;
  o.max_plans = a.all ? a.max_plans : 1;
  o.max_expansions = a.max_expansions;
  require_valid(o.validate());
  const sec::Planner planner(ontology);
  const auto result = sec::plan_task(planner, scene, targets, rules.get(), o, a.scene);

  std::string text;
  if (a.json) {
    text = sec::result_json(result, targets);
  } else {
    std::string title = a.scene + ": ";
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const auto& t = targets[k];
      title += (k ? ", " : "") + t.action + " " + t.main +
               (t.secondary.empty() ? "" : " -> " + t.secondary) +
               (t.primary.empty() ? "" : " (from " + t.primary + ")");
    }
    text = sec::result_text(result, title, a.max_plans);
  }
  if (a.output.empty()) {
    std::cout << text;
  } else {
    write_text_atomically(a.output, text);
  }
  if (!a.pddl_dir.empty()) {
    require(targets.size() == 1 && result.atomic.size() == 1,
            "--emit-pddl exports one SEC planning problem; it cannot be combined with recipes or "
            "with rules that add preparations");
    const sec::Goal goal =
        sec::make_goal(scene, ontology, result.atomic[0].action, result.atomic[0].main,
                       result.atomic[0].primary, result.atomic[0].secondary, a.scene);
    const auto files = sec::write_pddl(a.pddl_dir, scene, goal, ontology,
                                       result.plans.empty() ? nullptr : &result.plans.front());
    for (const auto& f : files) std::cerr << "aploop: wrote " << f << "\n";
  }
  if (result.status != sec::PlanStatus::kSolved) ctx.exit_code = kExitNegative;
}

void setup(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand(
      "plan", "Plan action sequences (SEC planner) that make a target action possible");
  cmd->add_option("scene", args->scene, "Scene file (aploop.scene/1 JSON)")->required();
  cmd->add_option("--action", args->action, "Target action (ontology name, e.g. \"put on top\")");
  cmd->add_option("--main", args->main, "Main object of the target (as named in the scene)");
  cmd->add_option("--secondary", args->secondary, "Secondary object (joins main; cut: the knife)");
  cmd->add_option("--primary", args->primary, "Primary object (main separates from it)");
  cmd->add_option("--max-length", args->max_length,
                  "Most actions per plan, the target included (default 6)");
  cmd->add_option("--rules", args->rules, "High-level rules and recipes (aploop.rules/1 JSON)");
  cmd->add_option("--recipe", args->recipe,
                  "Plan a recipe from the rules file instead of --action");
  cmd->add_flag("--all", args->all, "All solutions of the search tree, ranked (default: the best)");
  cmd->add_option("--max-plans", args->max_plans,
                  "With --all: how many plans to keep (default 20)");
  cmd->add_option("--max-expansions", args->max_expansions,
                  "Search budget in expanded scenes (default 200000)");
  cmd->add_flag("--json", args->json, "Print aploop.plan/1 JSON instead of text");
  cmd->add_option("--output", args->output, "Write the output to this file (atomically)");
  cmd->add_option("--emit-pddl", args->pddl_dir,
                  "Also write domain.pddl, problem.pddl and plan.txt (IPC plan format) to DIR");
  cmd->add_option("--data", args->data, "Ontology directory (default: the shipped data/sec)");
  cmd->footer(
      "Exit codes: 0 solved, 1 no plan within --max-length, 2 bad input.\n"
      "Example:\n"
      "  aploop plan data/scenarios/scenario2.json --action \"put on top\" \\\n"
      "      --main \"cutting board\" --secondary plate\n"
      "  aploop plan data/scenarios/scenario4.json --action cut --main cucumber \\\n"
      "      --secondary knife --rules data/rules/kitchen.json --json");
  cmd->callback([args, &ctx]() { run(*args, ctx); });
}

}  // namespace

APLOOP_COMMAND("plan", setup);

}  // namespace aploop::cli
