#include "aploop/sec/task.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/sec/replan.hpp"
#include "aploop/sec/scene_json.hpp"

namespace aploop::sec {
namespace {

const std::string kData = std::string(APLOOP_SOURCE_DIR) + "/data/";

std::vector<std::string> step_names(const Plan& p) {
  std::vector<std::string> out;
  for (const auto& s : p.steps) {
    out.push_back(s.action->name + " " + s.main +
                  (s.secondary.empty() ? "" : " -> " + s.secondary));
  }
  return out;
}

struct Fixture : ::testing::Test {
  const Ontology& ont = Ontology::builtin();
  Planner planner{ont};
  RuleSet kitchen = RuleSet::load(kData + "rules/kitchen.json", ont);
  Scene s4 = load_scene(kData + "scenarios/scenario4.json");
  std::vector<Target> cut{{"cut", "cucumber", "", "knife"}};
};

using Task = Fixture;

TEST_F(Task, Scenario4WithTheKitchenRuleCutsOnTheBoard) {
  const auto r = plan_task(planner, s4, cut, &kitchen, {}, "scenario4.json");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(
      step_names(r.plans[0]),
      (std::vector<std::string>{"put on top green apple -> table",
                                "put on top cucumber -> cutting board", "cut cucumber -> knife"}));
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("cut and chop happen on a cutting board"), std::string::npos);
  EXPECT_EQ(r.atomic.size(), 2u);  // the preparation and the cut
}

TEST_F(Task, Scenario4WithoutRulesCutsNowOnTheTable) {
  const auto r = plan_task(planner, s4, cut, nullptr, {}, "scenario4.json");
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(step_names(r.plans[0]), (std::vector<std::string>{"cut cucumber -> knife"}));
}

TEST_F(Task, Scenario4ReplansAfterTheMissedCutAndTheDroppedKnife) {
  const auto first = plan_task(planner, s4, cut, &kitchen, {}, "scenario4.json");
  ASSERT_EQ(first.status, PlanStatus::kSolved);
  const auto& plan = first.plans[0];
  // Vision did not see the cucumber fall into two pieces: the observation
  // after the cut equals the scene before it.
  const Scene& predicted = plan.scenes[3];
  const Scene observed = plan.scenes[2];
  const auto again = replan(planner, predicted, observed, cut, &kitchen, {}, "observed");
  EXPECT_TRUE(again.deviated);
  ASSERT_FALSE(again.differences.empty());
  EXPECT_EQ(again.differences[0], "'cucumber piece': predicted present, not observed");
  ASSERT_EQ(again.plan.status, PlanStatus::kSolved) << again.plan.message;
  EXPECT_EQ(step_names(again.plan.plans[0]), (std::vector<std::string>{"cut cucumber -> knife"}));
  // Then the knife slipped from the hand onto the table: the error routine
  // (a rule) puts it back into its holder first.
  Scene dropped = observed;
  const auto knife = *dropped.find("knife");
  dropped.set_rel(knife, *dropped.find("holder"), Rel::kN);
  dropped.set_rel(knife, *dropped.find("table"), Rel::kT);
  dropped.set_support(knife, static_cast<int>(*dropped.find("table")));
  dropped.validate("dropped");
  const auto routine = replan(planner, observed, dropped, cut, &kitchen, {}, "observed");
  EXPECT_TRUE(routine.deviated);
  ASSERT_EQ(routine.plan.status, PlanStatus::kSolved) << routine.plan.message;
  EXPECT_EQ(step_names(routine.plan.plans[0]),
            (std::vector<std::string>{"put on top knife -> holder", "cut cucumber -> knife"}));
  // No deviation: nothing to re-plan.
  EXPECT_FALSE(replan(planner, observed, observed, cut, &kitchen, {}, "x").deviated);
}

TEST_F(Task, ReplanReportsWhenNoPlanExists) {
  // The observation is a different scene (scenario 2's board under two
  // apples): re-planning "board onto plate" from it with at most one action
  // finds nothing, which is reported for escalation.
  PlannerOptions o;
  o.max_length = 1;
  const auto r = replan(planner, s4, load_scene(kData + "scenarios/scenario2.json"),
                        {{"put on top", "cutting board", "", "plate"}}, nullptr, o, "observed");
  EXPECT_TRUE(r.deviated);
  EXPECT_EQ(r.plan.status, PlanStatus::kUnsolvable);
  EXPECT_NE(r.plan.message.find("escalate to the human"), std::string::npos);
}

TEST_F(Task, PourTheSauceMeansPourTheBottleWithTheRule) {
  const Scene s3 = load_scene(kData + "scenarios/scenario3.json");
  const std::vector<Target> t{{"pour", "sauce", "", "bowl"}};
  EXPECT_THROW(plan_task(planner, s3, t, nullptr, {}, "scenario3.json"), Error);
  const auto r = plan_task(planner, s3, t, &kitchen, {}, "scenario3.json");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(step_names(r.plans[0]),
            (std::vector<std::string>{"put on top red apple -> table", "pour bottle -> bowl"}));
}

TEST_F(Task, OnlyLiquidsAreStirred) {
  const Scene s3 = load_scene(kData + "scenarios/scenario3.json");
  const auto r = plan_task(planner, s3, {{"stir", "red apple", "", ""}}, &kitchen, {}, "s3");
  EXPECT_EQ(r.status, PlanStatus::kUnsolvable);
  EXPECT_NE(r.message.find("only liquids are stirred"), std::string::npos) << r.message;
}

TEST_F(Task, NestedRecipeExpandsInOrderAndPlansEachPart) {
  EXPECT_EQ(kitchen.expand_recipe("prepare dinner").size(), 2u);
  EXPECT_EQ(kitchen.expand_recipe("prepare dinner")[1].action, "pour");
  // A kitchen holding everything: scenario 4 plus bowl, bottle and sauce.
  const Scene s = parse_scene(R"({"format": "aploop.scene/1", "objects": [
      {"id": 0, "name": "table", "kinds": ["support"]},
      {"id": 1, "name": "cucumber", "on": "table"},
      {"id": 2, "name": "cutting board", "kinds": ["cutting board"], "on": "table"},
      {"id": 3, "name": "holder", "kinds": ["holder"], "on": "table"},
      {"id": 4, "name": "knife", "on": "holder"},
      {"id": 5, "name": "bowl", "kinds": ["container"], "on": "table"},
      {"id": 6, "name": "bottle", "on": "table", "contains": "sauce"},
      {"id": 7, "name": "sauce", "kinds": ["liquid"], "absent": true}],
      "touching": [["table", "cucumber"], ["table", "cutting board"], ["table", "holder"],
                   ["holder", "knife"], ["table", "bowl"], ["table", "bottle"]]})",
                              "kitchen");
  const auto r = plan_task(planner, s, kitchen.expand_recipe("prepare dinner"), &kitchen, {}, "k");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(step_names(r.plans[0]),
            (std::vector<std::string>{"put on top cucumber -> cutting board",
                                      "cut cucumber -> knife", "pour bottle -> bowl"}));
}

TEST(Rules, BadRuleFilesNameTheProblem) {
  const auto& ont = Ontology::builtin();
  auto error_of = [&](const std::string& text) {
    try {
      (void)RuleSet::parse(text, "r.json", ont);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(R"({"format": "aploop.rules/1", "rules": [{"name": "x", "actions": ["fly"],
      "require": {"object": "main", "kind": "bird"}}]})")
                .find("unknown action 'fly'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "aploop.rules/1", "recipes": {"a": [{"recipe": "b"}],
      "b": [{"recipe": "a"}]}})")
                .find("contains itself"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "aploop.rules/1", "rules": [{"name": "x", "actions": ["push"],
      "require": {"object": "secondary", "kind": "y"}}]})")
                .find("has no such object role"),
            std::string::npos);
  EXPECT_NE(error_of("[1,").find("r.json: malformed JSON"), std::string::npos);
}

}  // namespace
}  // namespace aploop::sec
