// aploop execute: the closed action–perception loop in the physics simulator
// (docs/exec.md): plan, act with the simulated arm, observe, compare, re-plan
// or escalate; with --trials, the success rate over seeded runs.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aploop/core/data_dir.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/progress.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/animation.hpp"
#include "aploop/exec/executor.hpp"
#include "aploop/exec/observe_cloud.hpp"
#include "aploop/exec/snapshot.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/rules.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sim/tabletop_catalog.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_execute {
namespace {

namespace fs = std::filesystem;

struct ExecuteArgs {
  std::string world, scene, action, main, primary, secondary, rules, perception = "contacts",
                                                                     faults = "none", out;
  long long seed = 1;
  long long trials = 0;
  int max_replans = 4;
  bool overwrite = false, quiet = false, pictures = true, animation = false;
};

// The planner's scene for a world: the scenario's own scene file when the
// world is a shipped scenario (it knows hidden contents such as the sauce in
// the bottle), --scene when given, else one derived from the world.
sec::Scene reference_for(const ExecuteArgs& a, const sim::TabletopWorld& world) {
  if (!a.scene.empty()) return sec::load_scene(a.scene);
  const fs::path scenario = data_dir() / "scenarios" / (a.world + ".json");
  std::error_code ec;
  if (a.world.rfind("scenario", 0) == 0 && fs::exists(scenario, ec))
    return sec::load_scene(scenario);
  return exec::reference_scene(world);
}

// The physics bodies of the world; for a cut, the object to be cut is built
// in two welded halves (MuJoCo cannot fracture), the second named as the
// planner names the piece its cut spawns ("{main} piece"), and the tool
// passes through it.
std::vector<exec::PhysicsBody> bodies_for(const sim::TabletopWorld& world, const sec::Target& t,
                                          const sec::Ontology& ontology) {
  std::vector<exec::PhysicsBody> bodies = exec::physics_bodies(world);
  const sec::ActionDef* action = ontology.find(t.action);
  if (action == nullptr || t.action != "cut") return bodies;
  for (const auto& e : action->effect.events) {
    if (e.op != sec::EffectEvent::Op::kSpawn) continue;
    std::string piece = e.name;
    if (const auto pos = piece.find("{main}"); pos != std::string::npos)
      piece.replace(pos, 6, t.main);
    exec::make_cuttable(bodies, t.main, piece, t.secondary);
  }
  return bodies;
}

std::string step_line(const exec::ExecStep& s) {
  std::ostringstream out;
  out << "[plan " << s.replan << "] " << s.action << ": " << s.main;
  if (!s.secondary.empty()) out << " -> " << s.secondary;
  if (!s.primary.empty()) out << " (from " << s.primary << ")";
  out << " — " << exec::to_string(s.primitive.status);
  if (!s.primitive.message.empty()) out << ": " << s.primitive.message;
  if (s.primitive.content_in_target >= 0.0)
    out << " (" << format_fixed(100.0 * s.primitive.content_in_target, 0)
        << " % of the content inside)";
  if (s.action == "cut") out << (s.primitive.separated ? " (came apart)" : " (did not come apart)");
  char t[64];
  std::snprintf(t, sizeof t, "  [t %.1f–%.1f s]", s.t_start, s.t_end);
  out << t;
  return out.str();
}

std::string events_log(const exec::ExecutionResult& r) {
  std::ostringstream out;
  for (const auto& s : r.steps) {
    out << step_line(s) << "\n";
    for (const auto& f : s.faults) out << "  fault: " << f << "\n";
    out << "  predicted SEM:\n";
    std::istringstream p(s.predicted_sem);
    for (std::string line; std::getline(p, line);) out << "    " << line << "\n";
    out << "  observed SEM:\n";
    std::istringstream o(s.observed_sem);
    for (std::string line; std::getline(o, line);) out << "    " << line << "\n";
    for (const auto& d : s.differences) out << "  differs: " << d << "\n";
  }
  out << exec::to_string(r.status);
  if (!r.reason.empty()) out << ": " << r.reason;
  out << "\n";
  return out.str();
}

nlohmann::json run_json(const exec::ExecutionResult& r) {
  nlohmann::json j;
  j["status"] = std::string(exec::to_string(r.status));
  j["reason"] = r.reason;
  j["replans"] = r.replans;
  j["actions"] = r.steps.size();
  j["sim_time_s"] = r.sim_time;
  j["wall_time_s"] = r.wall_time;
  j["truth_agrees"] = r.truth_agrees;
  j["silent_failure"] = r.achieved() && !r.truth_agrees;
  if (r.poured_fraction >= 0.0) j["poured_fraction"] = r.poured_fraction;
  return j;
}

void run(const ExecuteArgs& a, Context& ctx) {
  require(a.perception == "contacts" || a.perception == "cloud", [&] {
    return "--perception " + printable(a.perception) + ": must be contacts or cloud";
  });
  require(a.trials >= 0 && a.trials <= 10'000, "--trials must be in [0, 10000]");
  require(a.seed >= 0, "--seed must be >= 0");
  require(!a.out.empty(), "execute: --out DIR is required");
  require(!a.action.empty() && !a.main.empty(), "execute: --action and --main are required");

  exec::ExecuteOptions options;
  options.faults = exec::parse_faults(a.faults);
  options.max_replans = a.max_replans;
  require_valid(options.validate());
  const sim::TabletopWorld world =
      sim::resolve_tabletop_world(a.world, static_cast<std::uint64_t>(a.seed));
  const sec::Scene reference = reference_for(a, world);
  const sec::Ontology& ontology = sec::Ontology::builtin();
  std::unique_ptr<sec::RuleSet> rules;
  if (!a.rules.empty())
    rules = std::make_unique<sec::RuleSet>(sec::RuleSet::load(a.rules, ontology));
  const sec::Target target{a.action, a.main, a.primary, a.secondary};
  // Bad targets (unknown action or object) are bad input: check before any work.
  (void)sec::make_goal(reference, ontology, a.action, a.main, a.primary, a.secondary, "execute");

  std::vector<fs::path> inputs;
  if (fs::exists(a.world)) inputs.emplace_back(a.world);
  if (!a.scene.empty()) inputs.emplace_back(a.scene);
  if (!a.rules.empty()) inputs.emplace_back(a.rules);
  StagedFolder staged(a.out, OutputRules{inputs, a.overwrite});
  const sec::Planner planner(ontology);

  const long long runs = std::max<long long>(1, a.trials);
  Progress progress("execute", static_cast<std::size_t>(runs), a.quiet || runs == 1);
  nlohmann::json trials = nlohmann::json::array();
  int successes = 0, escalations = 0, silent = 0;
  double replans = 0.0;
  exec::CloudLookStats looks;  // cloud mode: every trial's looks
  std::size_t animation_frames = 0;
  exec::ExecutionResult first;
  for (long long t = 0; t < runs; ++t) {
    exec::PhysicsWorld physics(bodies_for(world, target, ontology), exec::physics_options(world));
    options.seed = static_cast<std::uint64_t>(a.seed + t);
    std::shared_ptr<exec::CloudObserver> camera;
    if (a.perception == "cloud") {
      camera = std::make_shared<exec::CloudObserver>(exec::CloudObserveOptions{}, options.seed);
      options.observer = exec::cloud_observer(camera);
      options.clear_view = true;
    }
    int keyframe = 0;
    const bool pictures = a.pictures && t == 0;
    if (pictures) {
      fs::create_directories(staged.path() / "keyframes");
      write_image_in_staged_folder(staged.path() / "keyframes" / "00_start.png",
                                   exec::picture(physics, world));
    }
    const auto on_step = [&](const exec::ExecStep& s) {
      if (runs == 1 && !a.quiet) std::cerr << step_line(s) << "\n";
      if (!pictures) return;
      char name[64];
      std::snprintf(name, sizeof name, "%02d_%s.png", ++keyframe, s.action.c_str());
      std::string file = name;
      for (char& c : file) c = c == ' ' ? '_' : c;
      write_image_in_staged_folder(staged.path() / "keyframes" / file,
                                   exec::picture(physics, world));
      // Cloud mode: what the loop's camera saw at its last look.
      if (camera && !camera->last_view().empty()) {
        file.replace(file.size() - 4, 4, "_camera.png");
        write_image_in_staged_folder(staged.path() / "keyframes" / file, camera->last_view());
      }
    };
    // The first trial filmed (--animation): frames as the physics steps.
    std::unique_ptr<exec::AnimationRecorder> film;
    if (a.animation && t == 0) {
      film = std::make_unique<exec::AnimationRecorder>(physics, world,
                                                       staged.path() / "animation.mp4");
      film->capture();
    }
    exec::ExecutionResult r =
        exec::execute(physics, planner, reference, {target}, rules.get(), options, on_step);
    if (film) {
      film->capture();
      film->finish();
      animation_frames = film->frames();
    }
    if (camera) {
      looks.looks += camera->stats().looks;
      looks.render_seconds += camera->stats().render_seconds;
      looks.perceive_seconds += camera->stats().perceive_seconds;
    }
    successes += r.achieved() ? 1 : 0;
    escalations += r.achieved() ? 0 : 1;
    silent += (r.achieved() && !r.truth_agrees) ? 1 : 0;
    replans += r.replans;
    nlohmann::json j = run_json(r);
    j["seed"] = options.seed;
    trials.push_back(j);
    if (t == 0) first = std::move(r);
    progress.advance();
  }
  progress.finish();

  nlohmann::json summary;
  summary["format"] = "aploop.execute/1";
  summary["world"] = a.world;
  summary["target"] = {
      {"action", a.action}, {"main", a.main}, {"primary", a.primary}, {"secondary", a.secondary}};
  summary["faults"] = exec::to_string(options.faults);
  summary["perception"] = a.perception;
  summary.update(run_json(first));
  if (a.animation) summary["animation"] = {{"file", "animation.mp4"}, {"frames", animation_frames}};
  if (looks.looks > 0) {
    summary["cloud"] = {{"looks", looks.looks},
                        {"render_ms_per_look", 1e3 * looks.render_seconds / looks.looks},
                        {"perception_ms_per_look", 1e3 * looks.perceive_seconds / looks.looks}};
  }
  if (a.trials > 0) {
    summary["trials"] = runs;
    summary["successes"] = successes;
    summary["success_rate"] = static_cast<double>(successes) / static_cast<double>(runs);
    summary["escalations"] = escalations;
    summary["silent_failures"] = silent;
    summary["replans_mean"] = replans / static_cast<double>(runs);
    summary["runs"] = trials;
  }
  std::ofstream(staged.path() / "summary.json") << summary.dump(2) << "\n";
  std::ofstream(staged.path() / "events.log") << events_log(first);

  std::ostringstream report;
  report << "# aploop execute: " << a.action << " " << a.main
         << (a.secondary.empty() ? "" : " -> " + a.secondary) << "\n\n"
         << "World `" << a.world << "`, faults `" << exec::to_string(options.faults)
         << "`, perception `" << a.perception << "`, seed " << a.seed << ".\n\n"
         << "**" << exec::to_string(first.status) << "**"
         << (first.reason.empty() ? "" : ": " + first.reason) << " — " << first.steps.size()
         << " actions, " << first.replans << " re-plans, " << format_fixed(first.sim_time, 1)
         << " s simulated in " << format_fixed(first.wall_time, 2) << " s of wall time.\n\n";
  if (looks.looks > 0) {
    report << "Cloud perception: " << looks.looks << " looks, "
           << format_fixed(1e3 * looks.render_seconds / looks.looks, 0) << " ms rendering and "
           << format_fixed(1e3 * looks.perceive_seconds / looks.looks, 0)
           << " ms perception (cloud to SEM) per look.\n\n";
  }
  if (a.trials > 0) {
    report << "Trials: " << successes << " of " << runs << " achieved, " << escalations
           << " escalated, " << silent << " silent failures, "
           << format_fixed(replans / static_cast<double>(runs), 2) << " re-plans per run.\n\n";
  }
  report << "| # | action | result | faults | differences |\n|---|---|---|---|---|\n";
  int k = 0;
  for (const auto& s : first.steps) {
    std::string faults, diffs;
    for (const auto& f : s.faults) faults += (faults.empty() ? "" : "; ") + f;
    for (const auto& d : s.differences) diffs += (diffs.empty() ? "" : "; ") + d;
    report << "| " << ++k << " | " << s.action << ": " << s.main
           << (s.secondary.empty() ? "" : " -> " + s.secondary) << " | "
           << exec::to_string(s.primitive.status) << " | " << faults << " | " << diffs << " |\n";
  }
  if (a.pictures) report << "\nKeyframes (trial 0): `keyframes/`.\n";
  if (a.animation)
    report << "\nAnimation (trial 0): `animation.mp4`, " << animation_frames << " frames.\n";
  std::ofstream(staged.path() / "report.md") << report.str();
  staged.commit();
  std::cout << exec::to_string(first.status) << (first.reason.empty() ? "" : ": " + first.reason)
            << " (" << first.steps.size() << " actions, " << first.replans << " re-plans)";
  if (a.trials > 0)
    std::cout << "; trials " << successes << "/" << runs << " achieved, " << silent
              << " silent failures";
  std::cout << "\nwrote " << a.out << "\n";
  if (!first.achieved() || successes < runs) ctx.exit_code = kExitNegative;
}

void setup(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ExecuteArgs>();
  auto* cmd = app.add_subcommand(
      "execute",
      "Execute a target with the simulated arm: plan, act, observe, re-plan or escalate");
  cmd->add_option("world", args->world,
                  "Tabletop world: scenario1..4, geo1..3, random, or an aploop.tabletop/1 file")
      ->required();
  cmd->add_option(
      "--scene", args->scene,
      "Planner scene for the world (default: the scenario's, or derived from the world)");
  cmd->add_option("--action", args->action, "Target action (e.g. \"push together\")");
  cmd->add_option("--main", args->main, "Main object of the target");
  cmd->add_option("--secondary", args->secondary, "Secondary object (joins main)");
  cmd->add_option("--primary", args->primary, "Primary object (main separates from it)");
  cmd->add_option("--rules", args->rules, "High-level rules (aploop.rules/1 JSON)");
  cmd->add_option("--perception", args->perception,
                  "contacts (the simulator's contact list, default) or cloud (a simulated RGB-D "
                  "camera through the geometry module's SEM extraction)");
  cmd->add_option(
      "--faults", args->faults,
      "Fault rates per step: slip=R,push=R,dropout=R,spurious=R,cut-miss=R,cut-fail=R or all=R "
      "(default none)");
  cmd->add_option("--seed", args->seed, "Seed of faults and random worlds (default 1)");
  cmd->add_option("--trials", args->trials, "Run N seeded trials and report the success rate");
  cmd->add_option("--max-replans", args->max_replans, "Re-plans before escalating (default 4)");
  cmd->add_option("--out", args->out,
                  "Output folder: events.log, report.md, summary.json, keyframes/, "
                  "animation.mp4")
      ->required();
  cmd->add_flag("--overwrite", args->overwrite, "Replace an earlier aploop output folder");
  cmd->add_flag("--quiet", args->quiet, "No progress");
  cmd->add_flag("!--no-pictures", args->pictures, "Skip the keyframe pictures");
  cmd->add_flag("--animation", args->animation,
                "Film the first trial: animation.mp4 (H.264), 5 frames per simulated second");
  cmd->footer(
      "Exit codes: 0 achieved (every trial), 1 escalated (or a trial failed), 2 bad input.\n"
      "Example:\n"
      "  aploop execute scenario2 --action \"put on top\" --main \"cutting board\" \\\n"
      "      --secondary plate --out out/exec2\n"
      "  aploop execute scenario1 --action \"push together\" --main \"red apple\" \\\n"
      "      --secondary pedestal --faults all=0.2 --trials 20 --out out/exec1\n"
      "  aploop execute scenario1 --action \"push together\" --main \"red apple\" \\\n"
      "      --secondary pedestal --perception cloud --animation --out out/exec1-cloud\n"
      "  aploop execute scenario3 --action pour --main bottle --secondary bowl --out out/exec3\n"
      "  aploop execute scenario4 --action cut --main cucumber --secondary knife \\\n"
      "      --rules data/rules/kitchen.json --out out/exec4");
  cmd->callback([args, &ctx]() { run(*args, ctx); });
}

}  // namespace

APLOOP_COMMAND("execute", setup);

}  // namespace aploop::cli::cmd_execute
