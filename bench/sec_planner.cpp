// SEC planner speed (issue 5): each thesis scenario (goal: well under 1 ms) and
// random tabletop scenes of 10, 20 and 40 objects whose goals need 2–6 actions
// (goal: 20 objects, 6 actions under 50 ms). Reports median and worst wall
// time and scenes expanded. Run: build/bench/sec_planner_bench [seeds]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aploop/core/data_dir.hpp"
#include "aploop/core/stats.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/sec/planner.hpp"
#include "aploop/sec/random_scene.hpp"
#include "aploop/sec/rules.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/task.hpp"
#include "bench_cli.hpp"

using namespace aploop::sec;

namespace {

struct Stats {
  double median_ms = 0, worst_ms = 0;
  std::size_t median_expanded = 0, worst_expanded = 0;
};

Stats stats(const std::vector<double>& ms, const std::vector<std::size_t>& expanded) {
  const std::vector<double> ex(expanded.begin(), expanded.end());
  return {aploop::median(ms), *std::max_element(ms.begin(), ms.end()),
          static_cast<std::size_t>(std::lround(aploop::median(ex))),
          *std::max_element(expanded.begin(), expanded.end())};
}

}  // namespace

int main(int argc, char** argv) try {
  int seeds = 20;
  CLI::App app{
      "SEC planner speed: the four thesis scenarios (1000 runs each) and random tabletop "
      "scenes of 10, 20 and 40 objects whose goals need 2-6 actions.",
      "sec_planner_bench"};
  app.add_option("seeds", seeds, "Random scenes per (objects, actions) cell")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.footer("example: sec_planner_bench 20 > out/bench/sec_planner_bench.txt");
  if (const auto code = aploop::bench::parse_command_line(app, argc, argv)) return *code;
  const auto& ont = Ontology::builtin();
  const Planner planner(ont);
  const std::string data = aploop::data_dir().string();
  const RuleSet kitchen = RuleSet::load(data + "/rules/kitchen.json", ont);

  std::printf("SEC planner benchmark (A*, best plan), %d seeds per random cell\n\n", seeds);
  std::printf("%-34s %8s %11s %10s %9s %7s\n", "problem", "actions", "median ms", "worst ms",
              "expanded", "runs");
  struct Scenario {
    const char* label;
    const char* file;
    Target target;
    bool rules;
  };
  const Scenario scenarios[] = {
      {"scenario 1 push together",
       "scenario1.json",
       {"push together", "red apple", "", "pedestal"},
       false},
      {"scenario 2 put on top",
       "scenario2.json",
       {"put on top", "cutting board", "", "plate"},
       false},
      {"scenario 3 pour", "scenario3.json", {"pour", "bottle", "", "bowl"}, false},
      {"scenario 4 cut (no rules)", "scenario4.json", {"cut", "cucumber", "", "knife"}, false},
      {"scenario 4 cut (kitchen rules)", "scenario4.json", {"cut", "cucumber", "", "knife"}, true},
  };
  for (const auto& sc : scenarios) {
    const Scene scene = load_scene(data + "/scenarios/" + sc.file);
    std::vector<double> ms;
    std::vector<std::size_t> ex;
    std::size_t actions = 0;
    for (int rep = 0; rep < 1000; ++rep) {
      const aploop::Stopwatch watch;
      const auto r =
          plan_task(planner, scene, {sc.target}, sc.rules ? &kitchen : nullptr, {}, sc.file);
      ms.push_back(watch.elapsed_ms());
      ex.push_back(r.expanded);
      actions = r.plans.empty() ? 0 : r.plans[0].actions();
    }
    const auto s = stats(ms, ex);
    std::printf("%-34s %8zu %11.4f %10.4f %9zu %7zu\n", sc.label, actions, s.median_ms, s.worst_ms,
                s.median_expanded, ms.size());
  }
  std::printf("\n%-34s %8s %11s %10s %9s %9s\n", "random tabletop (put on top)", "actions",
              "median ms", "worst ms", "exp. med", "exp. max");
  bool goal_met = true;
  for (const std::size_t n : {10u, 20u, 40u}) {
    for (int k = 2; k <= 6; ++k) {
      std::vector<double> ms;
      std::vector<std::size_t> ex;
      for (int seed = 0; seed < seeds; ++seed) {
        // k actions: k - 1 tower objects split between main and secondary.
        const int blockers = k - 1;
        const int on_main = seed % (blockers + 1);
        const auto p = tower_problem(n, on_main, blockers - on_main, 1000 * k + seed);
        const Goal g = make_goal(p.scene, ont, "put on top", p.main, "", p.secondary, "bench");
        const aploop::Stopwatch watch;
        const auto r = planner.plan(p.scene, g, {});
        ms.push_back(watch.elapsed_ms());
        ex.push_back(r.expanded);
        if (r.status != PlanStatus::kSolved || static_cast<int>(r.plans[0].actions()) != k) {
          std::printf("unexpected result for n=%zu k=%d seed=%d: %s\n", n, k, seed,
                      r.message.c_str());
          return 1;
        }
      }
      const auto s = stats(ms, ex);
      char label[64];
      std::snprintf(label, sizeof label, "%zu objects", n);
      std::printf("%-34s %8d %11.3f %10.3f %9zu %9zu\n", label, k, s.median_ms, s.worst_ms,
                  s.median_expanded, s.worst_expanded);
      if (n == 20 && k == 6 && s.worst_ms >= 50.0) goal_met = false;
    }
  }
  std::printf("\ngoal 20 objects / 6 actions < 50 ms (worst case): %s\n",
              goal_met ? "met" : "MISSED");
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "sec_planner_bench: error: %s\n", e.what());
  return 2;
}
