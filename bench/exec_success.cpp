// Execution-loop benchmark (issue 11, "Measured"): for each scenario and each
// fault setting, N seeded trials of `aploop execute`'s loop; prints the
// success rate, escalations, silent failures (claimed success that the
// simulator's own contacts contradict), re-plans and actions per success,
// simulated time per task, wall time per loop iteration and the real-time
// factor on one core. It counts the faults that struck (per kind) and
// sorts every run that did not succeed: a correct escalation when the
// simulator's true state leaves no recovery (an object the task needs off
// the table or out of reach, exec/recovery.hpp), a failure otherwise.
//
// With --perception cloud the loop sees through the simulated RGB-D camera
// and the geometry module's SEM extraction (exec/observe_cloud.hpp); the
// last column is then the time per look (rendering + cloud to SEM).
//
//   build/bench/exec_success_bench --trials 20
//   build/bench/exec_success_bench --trials 20 --perception cloud --setting none
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "aploop/core/data_dir.hpp"
#include "aploop/exec/executor.hpp"
#include "aploop/exec/observe_cloud.hpp"
#include "aploop/exec/recovery.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/rules.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sim/tabletop_catalog.hpp"

namespace {

struct Scenario {
  const char* world;
  aploop::sec::Target target;
  const char* rules = nullptr;  ///< high-level rules (data/rules/...), or none
  /// Bodies the task needs besides the target's (the rules' cutting board).
  std::vector<std::string> also_needed = {};
};

}  // namespace

int main(int argc, char** argv) {
  using namespace aploop;
  CLI::App app("Execution loop: success rate per scenario and fault setting");
  int trials = 20;
  std::uint64_t seed = 1;
  app.add_option("--trials", trials, "Trials per scenario and setting (default 20)");
  app.add_option("--seed", seed, "First seed (default 1)");
  std::vector<std::string> only_worlds, only_settings;
  app.add_option("--world", only_worlds, "Only these scenarios (default: all four)");
  app.add_option("--setting", only_settings,
                 "Only these fault settings: none, slip, push, dropout, spurious, cut-miss, "
                 "cut-fail, all (default: all)");
  std::string perception = "contacts";
  app.add_option("--perception", perception, "contacts (default) or cloud")
      ->check(CLI::IsMember({"contacts", "cloud"}));
  bool details = false;
  app.add_flag("--details", details,
               "Print each run that did not succeed (its steps, reason and class) to stderr");
  CLI11_PARSE(app, argc, argv);

  const std::vector<Scenario> scenarios = {
      {"scenario1", {"push together", "red apple", "", "pedestal"}},
      {"scenario2", {"put on top", "cutting board", "", "plate"}},
      {"scenario3", {"pour", "bottle", "", "bowl"}},
      {"scenario4", {"cut", "cucumber", "", "knife"}, "kitchen.json", {"cutting board"}},
  };
  const std::vector<std::pair<const char*, const char*>> settings = {
      {"none", "none"},
      {"slip 20 %", "slip=0.2"},
      {"push 20 %", "push=0.2"},
      {"dropout 20 %", "dropout=0.2"},
      {"spurious 20 %", "spurious=0.2"},
      {"cut-miss 20 %", "cut-miss=0.2"},
      {"cut-fail 20 %", "cut-fail=0.2"},
      {"all 10 %", "all=0.1"},
  };
  const auto wanted = [](const std::vector<std::string>& only, const std::string& name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  };
  const sec::Planner planner(sec::Ontology::builtin());
  std::printf(
      "| scenario | faults | trials | success | success where a recovery exists | escalated: no "
      "recovery | failed: recovery existed | silent | faults struck | re-plans/success | "
      "actions/success | sim s/task | wall ms/iteration | real-time factor | poured |%s\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|%s\n",
      perception == "cloud" ? " looks/task | ms/look (render + SEM) |" : "",
      perception == "cloud" ? "---|---|" : "");
  for (const auto& sc : scenarios) {
    if (!wanted(only_worlds, sc.world)) continue;
    const sim::TabletopWorld world = sim::load_tabletop_world(sc.world);
    const sec::Scene reference =
        sec::load_scene(data_dir() / "scenarios" / (std::string(sc.world) + ".json"));
    std::unique_ptr<sec::RuleSet> rules;
    if (sc.rules != nullptr) {
      rules = std::make_unique<sec::RuleSet>(
          sec::RuleSet::load(data_dir() / "rules" / sc.rules, sec::Ontology::builtin()));
    }
    std::vector<exec::PhysicsBody> bodies = exec::physics_bodies(world);
    if (sc.target.action == "cut") {
      // As `aploop execute` builds it: the cucumber in welded halves.
      exec::make_cuttable(bodies, sc.target.main, sc.target.main + " piece", sc.target.secondary);
    }
    for (const auto& [label, faults] : settings) {
      const std::string key(label);
      if (!wanted(only_settings, key.substr(0, key.find(' ')))) continue;
      int successes = 0, silent = 0, pours = 0, no_recovery = 0, failed = 0;
      exec::FaultCounts struck;
      double replans = 0, actions = 0, sim_time = 0, wall = 0, iterations = 0, poured = 0;
      exec::CloudLookStats looks;
      for (int t = 0; t < trials; ++t) {
        exec::PhysicsWorld physics(bodies, exec::physics_options(world));
        exec::ExecuteOptions options;
        options.faults = exec::parse_faults(faults);
        options.seed = seed + static_cast<std::uint64_t>(t);
        std::shared_ptr<exec::CloudObserver> camera;
        if (perception == "cloud") {
          camera = std::make_shared<exec::CloudObserver>(exec::CloudObserveOptions{}, options.seed);
          options.observer = exec::cloud_observer(camera);
          options.clear_view = true;
        }
        const exec::ExecutionResult r =
            exec::execute(physics, planner, reference, {sc.target}, rules.get(), options);
        struck += r.struck;
        if (camera) {
          looks.looks += camera->stats().looks;
          looks.render_seconds += camera->stats().render_seconds;
          looks.perceive_seconds += camera->stats().perceive_seconds;
        }
        if (!r.achieved()) {
          std::vector<std::string> needed = sc.also_needed;
          for (const std::string* role :
               {&sc.target.main, &sc.target.primary, &sc.target.secondary})
            if (!role->empty()) needed.push_back(*role);
          const std::string why = exec::no_recovery_reason(physics, "table", needed);
          ++(why.empty() ? failed : no_recovery);
          if (details) {
            std::fprintf(
                stderr, "%s %s seed %llu: %s -- %s; faults %s\n", sc.world, label,
                static_cast<unsigned long long>(options.seed), r.reason.c_str(),
                why.empty() ? "FAILED, a recovery existed" : ("no recovery: " + why).c_str(),
                exec::to_string(r.struck).c_str());
            for (const auto& st : r.steps) {
              std::fprintf(stderr, "  [plan %d] %s %s -> %s%s: %s %s\n", st.replan,
                           st.action.c_str(), st.main.c_str(), st.secondary.c_str(),
                           st.primary.c_str(),
                           std::string(exec::to_string(st.primitive.status)).c_str(),
                           st.primitive.message.c_str());
              for (const auto& f : st.faults) std::fprintf(stderr, "      fault: %s\n", f.c_str());
              for (const auto& d : st.differences)
                std::fprintf(stderr, "      diff: %s\n", d.c_str());
            }
          }
        }
        if (r.poured_fraction >= 0.0) {
          ++pours;
          poured += r.poured_fraction;
        }
        if (r.achieved()) {
          ++successes;
          replans += r.replans;
          actions += static_cast<double>(r.steps.size());
          if (!r.truth_agrees) ++silent;
        }
        sim_time += r.sim_time;
        wall += r.wall_time;
        iterations += static_cast<double>(r.steps.size());
      }
      const double s = std::max(successes, 1);
      char pour[32] = "–";
      if (pours > 0) std::snprintf(pour, sizeof pour, "%.0f %%", 100.0 * poured / pours);
      const int recoverable = trials - no_recovery;
      char rec[32] = "–";
      if (recoverable > 0)
        std::snprintf(rec, sizeof rec, "%.0f %% (%d/%d)", 100.0 * successes / recoverable,
                      successes, recoverable);
      char cloud[96] = "";
      if (looks.looks > 0)
        std::snprintf(cloud, sizeof cloud, " %.1f | %.0f (%.0f + %.0f) |",
                      static_cast<double>(looks.looks) / trials,
                      1e3 * (looks.render_seconds + looks.perceive_seconds) / looks.looks,
                      1e3 * looks.render_seconds / looks.looks,
                      1e3 * looks.perceive_seconds / looks.looks);
      std::printf(
          "| %s | %s | %d | %.0f %% | %s | %d | %d | %d | %s | %.2f | %.2f | %.1f | %.0f | %.1f | "
          "%s |%s\n",
          sc.world, label, trials, 100.0 * successes / trials, rec, no_recovery, failed, silent,
          exec::to_string(struck).c_str(), replans / s, actions / s, sim_time / trials,
          1e3 * wall / std::max(iterations, 1.0), sim_time / std::max(wall, 1e-9), pour, cloud);
      std::fflush(stdout);
    }
  }
  return 0;
}
