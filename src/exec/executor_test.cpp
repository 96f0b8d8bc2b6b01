#include "aploop/exec/executor.hpp"

#include <gtest/gtest.h>

#include "aploop/core/data_dir.hpp"
#include "aploop/core/error.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/rules.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sim/tabletop_catalog.hpp"

namespace aploop::exec {
namespace {

struct ScenarioRun {
  ExecutionResult result;
  std::unique_ptr<PhysicsWorld> world;
};

ScenarioRun run_scenario(const std::string& name, const sec::Target& target,
                         const std::string& rules = {}, const ExecuteOptions& options = {}) {
  const sim::TabletopWorld tabletop = sim::load_tabletop_world(name);
  const sec::Scene reference = sec::load_scene(data_dir() / "scenarios" / (name + ".json"));
  std::vector<PhysicsBody> bodies = physics_bodies(tabletop);
  // As `aploop execute` builds a cut: the object in two welded halves, the
  // second named as the planner's cut spawns it.
  if (target.action == "cut")
    make_cuttable(bodies, target.main, target.main + " piece", target.secondary);
  ScenarioRun run;
  run.world = std::make_unique<PhysicsWorld>(std::move(bodies), physics_options(tabletop));
  const sec::Ontology& ontology = sec::Ontology::builtin();
  const sec::Planner planner(ontology);
  std::unique_ptr<sec::RuleSet> rule_set;
  if (!rules.empty()) {
    rule_set =
        std::make_unique<sec::RuleSet>(sec::RuleSet::load(data_dir() / "rules" / rules, ontology));
  }
  run.result = execute(*run.world, planner, reference, {target}, rule_set.get(), options);
  return run;
}

void print(const ExecutionResult& r) {
  for (const auto& s : r.steps) {
    std::printf("  [plan %d] %s %s -> %s%s: %s %s (%.1f-%.1f s)\n", s.replan, s.action.c_str(),
                s.main.c_str(), s.secondary.c_str(), s.primary.c_str(),
                std::string(to_string(s.primitive.status)).c_str(), s.primitive.message.c_str(),
                s.t_start, s.t_end);
    for (const auto& d : s.differences) std::printf("      %s\n", d.c_str());
  }
  std::printf("  %s %s, %d re-plans, %.1f s simulated, %.2f s wall\n",
              std::string(to_string(r.status)).c_str(), r.reason.c_str(), r.replans, r.sim_time,
              r.wall_time);
}

TEST(Execute, Scenario1PushesTheRedAppleToThePedestal) {
  const ScenarioRun run = run_scenario("scenario1", {"push together", "red apple", "", "pedestal"});
  print(run.result);
  ASSERT_TRUE(run.result.achieved()) << run.result.reason;
  const sec::Scene& s = run.result.final_scene;
  EXPECT_TRUE(s.touching(*s.find("red apple"), *s.find("pedestal")));
}

TEST(Execute, Scenario2ClearsTheBoardAndPutsItOnThePlate) {
  const ScenarioRun run = run_scenario("scenario2", {"put on top", "cutting board", "", "plate"});
  print(run.result);
  ASSERT_TRUE(run.result.achieved()) << run.result.reason;
  const sec::Scene& s = run.result.final_scene;
  EXPECT_EQ(s.support(*s.find("cutting board")), static_cast<int>(*s.find("plate")));
  EXPECT_GE(run.result.steps.size(), 3u);
}

// Scenario 4 with the kitchen rules: the apple off the board, the cucumber
// onto it, the cut; the piece the planner predicts is observed, touching the
// cucumber and the board, and the knife is back in its holder.
TEST(Execute, Scenario4CutsTheCucumberOnTheBoard) {
  const ScenarioRun run =
      run_scenario("scenario4", {"cut", "cucumber", "", "knife"}, "kitchen.json");
  print(run.result);
  ASSERT_TRUE(run.result.achieved()) << run.result.reason;
  const sec::Scene& s = run.result.final_scene;
  const auto piece = s.find("cucumber piece");
  ASSERT_TRUE(piece.has_value());
  EXPECT_TRUE(s.touching(*piece, *s.find("cucumber")));
  EXPECT_EQ(s.support(*piece), static_cast<int>(*s.find("cutting board")));
  EXPECT_EQ(s.support(*s.find("knife")), static_cast<int>(*s.find("holder")));
  EXPECT_TRUE(run.world->separated("cucumber"));
  EXPECT_TRUE(run.result.truth_agrees);
}

// A cut that never separates: the piece is never seen, the loop cuts again
// and finally escalates; it never claims the cut.
TEST(Execute, CutThatNeverSeparatesIsNeverClaimed) {
  ExecuteOptions options;
  options.faults.cut_fail = 1.0;
  options.max_replans = 3;  // room for "cut again" twice
  const ScenarioRun run =
      run_scenario("scenario4", {"cut", "cucumber", "", "knife"}, "kitchen.json", options);
  print(run.result);
  EXPECT_FALSE(run.result.achieved());
  EXPECT_FALSE(run.world->separated("cucumber"));
  int cuts = 0;
  for (const auto& step : run.result.steps) cuts += step.action == "cut" ? 1 : 0;
  EXPECT_GE(cuts, 2) << "the loop cuts again when no piece is seen";
  EXPECT_FALSE(run.result.final_scene.find("cucumber piece").has_value() &&
               run.result.final_scene.present(*run.result.final_scene.find("cucumber piece")));
}

// A cut that misses: the stroke passes beside the cucumber on the arm's
// side and is counted as struck (on the far side its start was out of reach,
// and backing off then dropped the knife mid-air, seeds 2, 3 and 9 of the
// benchmark); the knife is still in the world's hands, not lost.
TEST(Execute, CutMissIsAMissThatStrikesAndKeepsTheKnife) {
  ExecuteOptions options;
  options.faults.cut_miss = 1.0;
  options.max_replans = 1;
  const ScenarioRun run =
      run_scenario("scenario4", {"cut", "cucumber", "", "knife"}, "kitchen.json", options);
  print(run.result);
  EXPECT_FALSE(run.result.achieved());
  EXPECT_GE(run.result.struck.cut_miss, 1);
  EXPECT_FALSE(run.world->separated("cucumber"));
  bool stroked = false;
  for (const auto& step : run.result.steps) stroked = stroked || step.primitive.stroked;
  EXPECT_TRUE(stroked) << "the miss is a stroke beside the object, not an unreachable one";
  const sec::Scene& s = run.result.final_scene;
  ASSERT_TRUE(s.find("knife").has_value());
  EXPECT_TRUE(s.present(*s.find("knife")));
}

TEST(Execute, ActionWithoutAPrimitiveEscalatesAndSaysWhy) {
  // Chop (a piece off the cucumber by hand) has no movement primitive.
  const ScenarioRun run = run_scenario("scenario4", {"chop", "cucumber", "", ""});
  print(run.result);
  EXPECT_FALSE(run.result.achieved());
  EXPECT_NE(run.result.reason.find("no movement primitive for 'chop'"), std::string::npos)
      << run.result.reason;
}

}  // namespace
}  // namespace aploop::exec

namespace aploop::exec {
namespace {

ExecutionResult run_with_faults(const std::string& name, const sec::Target& target,
                                const std::string& faults, std::uint64_t seed) {
  const sim::TabletopWorld tabletop = sim::load_tabletop_world(name);
  const sec::Scene reference = sec::load_scene(data_dir() / "scenarios" / (name + ".json"));
  PhysicsWorld world(physics_bodies(tabletop), physics_options(tabletop));
  const sec::Planner planner(sec::Ontology::builtin());
  ExecuteOptions options;
  options.faults = parse_faults(faults);
  options.seed = seed;
  return execute(world, planner, reference, {target}, nullptr, options);
}

TEST(Faults, ParseNamesAndRates) {
  const FaultRates r = parse_faults("slip=0.2,push=0.1");
  EXPECT_DOUBLE_EQ(r.slip, 0.2);
  EXPECT_DOUBLE_EQ(r.push, 0.1);
  EXPECT_DOUBLE_EQ(r.dropout, 0.0);
  EXPECT_EQ(to_string(r), "slip=0.2,push=0.1");
  EXPECT_EQ(to_string(parse_faults("none")), "none");
  EXPECT_DOUBLE_EQ(parse_faults("all=0.1").spurious, 0.1);
  EXPECT_THROW((void)parse_faults("slip=2"), Error);
  EXPECT_THROW((void)parse_faults("slip=-0.1"), Error);
  EXPECT_THROW((void)parse_faults("slipp=0.1"), Error);
  EXPECT_THROW((void)parse_faults("slip"), Error);
  EXPECT_THROW((void)parse_faults("slip=0.1x"), Error);
}

TEST(Faults, SameSeedSameRun) {
  const sec::Target t{"put on top", "cutting board", "", "plate"};
  const ExecutionResult a = run_with_faults("scenario2", t, "all=0.2", 5);
  const ExecutionResult b = run_with_faults("scenario2", t, "all=0.2", 5);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  EXPECT_EQ(a.status, b.status);
  EXPECT_DOUBLE_EQ(a.sim_time, b.sim_time);
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].faults, b.steps[i].faults);
    EXPECT_EQ(a.steps[i].observed_sem, b.steps[i].observed_sem);
  }
}

TEST(Faults, PerceptionSlipsAreSeenThroughBySecondLooks) {
  const ExecutionResult r = run_with_faults(
      "scenario1", {"push together", "red apple", "", "pedestal"}, "dropout=0.2,spurious=0.2", 3);
  print(r);
  int injected = 0;
  for (const auto& s : r.steps) injected += static_cast<int>(s.faults.size());
  EXPECT_GT(injected, 0);
  ASSERT_TRUE(r.achieved()) << r.reason;
}

TEST(Faults, StruckFaultsAreCountedPerKind) {
  FaultInjector injector(parse_faults("dropout=1"), 1);
  Observation o;
  o.scene = sec::load_scene(data_dir() / "scenarios" / "scenario1.json");
  EXPECT_NE(injector.corrupt(o).find("dropout"), std::string::npos);
  EXPECT_EQ(injector.struck().dropout, 1);
  EXPECT_EQ(injector.struck().total(), 1);
  FaultCounts sum;
  sum += injector.struck();
  sum += injector.struck();
  EXPECT_EQ(to_string(sum), "dropout 2");
  EXPECT_EQ(to_string(FaultCounts{}), "none");
}

TEST(Faults, GraspThatAlwaysSlipsEscalatesAndNeverClaimsSuccess) {
  const ExecutionResult r =
      run_with_faults("scenario2", {"put on top", "cutting board", "", "plate"}, "slip=1", 1);
  print(r);
  EXPECT_FALSE(r.achieved());
  EXPECT_FALSE(r.reason.empty());
}

}  // namespace
}  // namespace aploop::exec
