// aploop plan: SEC planning from a scene file to a target action (docs/sec.md).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/sec/pddl.hpp"
#include "aploop/sec/plan_format.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/task.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_plan {
namespace {

struct PlanArgs {
  std::string scene, action, main, primary, secondary, rules, recipe, data, output, pddl_dir;
  int max_length = 6;
  // Signed, so that "-1" is read as -1 and refused, not wrapped to 2^64 - 1.
  long long max_plans = 20;
  long long max_expansions = 200'000;
  bool all = false;
  bool json = false;
};

/// Most plans --all keeps and prints: each is ranked into a sorted list and
/// printed, so an unbounded count made `--max-plans -1` run for ever.
constexpr long long kMaxPlansLimit = 10'000;
/// Largest search budget (expanded scenes); about 10 GB of scenes at the limit.
constexpr long long kMaxExpansionsLimit = 100'000'000;

/// A folder for --emit-pddl that this run creates: removed again (if still
/// empty) unless the outputs were committed.
class CreatedFolder {
 public:
  explicit CreatedFolder(const std::filesystem::path& dir) : dir_(dir) {
    std::error_code ec;
    require(!std::filesystem::exists(dir, ec) || std::filesystem::is_directory(dir, ec),
            [&] { return "--emit-pddl " + dir.string() + ": exists and is not a folder"; });
    created_ = std::filesystem::create_directories(dir, ec);
    require(!ec, [&] {
      return "--emit-pddl " + dir.string() + ": cannot create folder (" + ec.message() + ")";
    });
  }
  ~CreatedFolder() {
    std::error_code ec;
    if (created_ && !kept_) std::filesystem::remove(dir_, ec);
  }
  CreatedFolder(const CreatedFolder&) = delete;
  CreatedFolder& operator=(const CreatedFolder&) = delete;
  void keep() { kept_ = true; }

 private:
  std::filesystem::path dir_;
  bool created_ = false, kept_ = false;
};

void run(const PlanArgs& a, Context& ctx) {
  require(a.max_plans >= 1 && a.max_plans <= kMaxPlansLimit, [&] {
    return "--max-plans " + std::to_string(a.max_plans) + ": must be in 1.." +
           std::to_string(kMaxPlansLimit);
  });
  require(a.max_expansions >= 1 && a.max_expansions <= kMaxExpansionsLimit, [&] {
    return "--max-expansions " + std::to_string(a.max_expansions) + ": must be in 1.." +
           std::to_string(kMaxExpansionsLimit);
  });
  require(a.pddl_dir.empty() || a.recipe.empty(), [&] {
    return "--emit-pddl exports one planning problem, but --recipe '" + a.recipe +
           "' plans several targets; leave out one of them";
  });
  const std::filesystem::path data_dir =
      a.data.empty() ? sec::Ontology::default_dir() : std::filesystem::path(a.data);
  const sec::Ontology ontology = sec::Ontology::load(data_dir);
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
  o.max_plans = a.all ? static_cast<std::size_t>(a.max_plans) : 1;
  o.max_expansions = static_cast<std::size_t>(a.max_expansions);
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
    text = sec::result_text(result, title, static_cast<std::size_t>(a.max_plans));
  }
  // Every output is built before any is written, and all are committed
  // together: a refused --emit-pddl leaves no --output behind either.
  std::optional<sec::PddlTexts> pddl;
  if (!a.pddl_dir.empty()) {
    require(result.atomic.size() == 1, [&] {
      return "--emit-pddl exports one planning problem, but the rules in " + a.rules + " made " +
             std::to_string(result.atomic.size()) +
             " targets of it (preparations); plan without --rules to export it";
    });
    const sec::Goal goal =
        sec::make_goal(scene, ontology, result.atomic[0].action, result.atomic[0].main,
                       result.atomic[0].primary, result.atomic[0].secondary, a.scene);
    pddl =
        sec::to_pddl(scene, goal, ontology, result.plans.empty() ? nullptr : &result.plans.front());
  }
  OutputRules rules_out{{a.scene, data_dir}, false};
  if (!a.rules.empty()) rules_out.inputs.emplace_back(a.rules);
  StagedFiles files(rules_out);
  if (!a.output.empty()) {
    const auto tmp = files.stage(a.output);
    write_text_atomically(tmp, text);
  }
  std::optional<CreatedFolder> pddl_folder;
  std::vector<std::string> pddl_files;
  if (pddl) {
    pddl_folder.emplace(a.pddl_dir);
    pddl_files = sec::stage_pddl(a.pddl_dir, *pddl, files);
  }
  files.commit();
  if (pddl_folder) pddl_folder->keep();
  if (a.output.empty()) std::cout << text;
  for (const auto& f : pddl_files) std::cerr << "aploop: wrote " << f << "\n";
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

}  // namespace aploop::cli::cmd_plan
