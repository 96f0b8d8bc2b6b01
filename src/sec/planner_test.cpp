#include "aploop/sec/planner.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/structure.hpp"
#include "scenario_test_data.hpp"

namespace aploop::sec {
namespace {

using test::kScenarioDir;

struct Expect {
  std::string action, main, second;
};

// "action main -> second" per step, for readable comparisons.
std::vector<std::string> describe(const Plan& p) {
  std::vector<std::string> out;
  for (const auto& s : p.steps) {
    std::string d = s.action->name + " " + s.main;
    if (!s.secondary.empty()) d += " -> " + s.secondary;
    if (!s.primary.empty()) d += " from " + s.primary;
    out.push_back(d);
  }
  return out;
}

PlanResult plan_scenario(const std::string& file, const std::string& action,
                         const std::string& main, const std::string& secondary,
                         PlannerOptions o = {}) {
  const Scene s = load_scene(kScenarioDir + file);
  const Planner planner(Ontology::builtin());
  const Goal g = make_goal(s, Ontology::builtin(), action, main, "", secondary, file);
  auto r = planner.plan(s, g, o);
  for (const auto& p : r.plans) EXPECT_EQ(check_plan(s, g, p), "");
  return r;
}

TEST(Scenarios, OnePushRedAppleToPedestalIsTheTargetAlone) {
  const auto r = plan_scenario("scenario1.json", "push together", "red apple", "pedestal");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(describe(r.plans[0]),
            (std::vector<std::string>{"push together red apple -> pedestal"}));
  const auto& end = r.plans[0].scenes.back();
  EXPECT_TRUE(summarize(end, *end.find("red apple")).neighbour);  // main shows shape 2
}

TEST(Scenarios, TwoClearTheBoardInIdOrderThenPlaceIt) {
  const auto r = plan_scenario("scenario2.json", "put on top", "cutting board", "plate");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(describe(r.plans[0]), (std::vector<std::string>{"put on top red apple -> table",
                                                            "put on top green apple -> table",
                                                            "put on top cutting board -> plate"}));
  EXPECT_EQ(r.plans[0].sec_length, 12);
}

TEST(Scenarios, ThreeEmptyTheBowlThenPour) {
  const auto r = plan_scenario("scenario3.json", "pour", "bottle", "bowl");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(describe(r.plans[0]),
            (std::vector<std::string>{"put on top red apple -> table", "pour bottle -> bowl"}));
  const auto& end = r.plans[0].scenes.back();
  const auto sauce = *end.find("sauce");
  EXPECT_TRUE(end.present(sauce));
  EXPECT_EQ(end.support(sauce), static_cast<int>(*end.find("bowl")));
  EXPECT_EQ(end.content(*end.find("bottle")), kNone);
}

TEST(Scenarios, ThreePourTheAbsentSauceIsBadInput) {
  const Scene s = load_scene(kScenarioDir + "scenario3.json");
  try {
    (void)make_goal(s, Ontology::builtin(), "pour", "sauce", "", "bowl", "scenario3.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "scenario3.json: target main 'sauce' is absent (A) in the scene");
  }
}

TEST(Scenarios, FourWithoutRulesCutsNow) {
  const auto r = plan_scenario("scenario4.json", "cut", "cucumber", "knife");
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_EQ(describe(r.plans[0]), (std::vector<std::string>{"cut cucumber -> knife"}));
  const auto& end = r.plans[0].scenes.back();
  const auto piece = end.find("cucumber piece");
  ASSERT_TRUE(piece.has_value());
  EXPECT_TRUE(end.touching(*piece, *end.find("cucumber")));
  EXPECT_EQ(end.support(*piece), static_cast<int>(*end.find("table")));
  EXPECT_EQ(end.support(*end.find("knife")), static_cast<int>(*end.find("holder")));
}

TEST(Scenarios, AllModeAgreesWithBestAndRanksEveryTreeSolution) {
  PlannerOptions o;
  o.all = true;
  o.max_length = 4;
  const auto all = plan_scenario("scenario2.json", "put on top", "cutting board", "plate", o);
  ASSERT_EQ(all.status, PlanStatus::kSolved);
  const auto best = plan_scenario("scenario2.json", "put on top", "cutting board", "plate");
  EXPECT_EQ(describe(all.plans[0]), describe(best.plans[0]));
  EXPECT_GT(all.solutions, 2u);
  for (std::size_t k = 1; k < all.plans.size(); ++k) {
    EXPECT_FALSE(ranks_before(all.plans[k], all.plans[k - 1])) << k;
    EXPECT_LE(all.plans[k].actions(), 4u);
  }
  // Ties of length and SEC length break by object ids: the green apple onto
  // the red one (id 1) comes right after the green apple onto the table (id 0).
  ASSERT_GE(all.plans.size(), 2u);
  EXPECT_EQ(all.plans[1].sec_length, all.plans[0].sec_length);
  EXPECT_EQ(describe(all.plans[1])[1], "put on top green apple -> red apple");
}

TEST(Scenarios, MaxLengthTooShortIsUnsolvableWithAReason) {
  PlannerOptions o;
  o.max_length = 2;
  const auto r = plan_scenario("scenario2.json", "put on top", "cutting board", "plate", o);
  EXPECT_EQ(r.status, PlanStatus::kUnsolvable);
  EXPECT_TRUE(r.plans.empty());
  EXPECT_NE(r.message.find("at most 2 action(s)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("has shape 3"), std::string::npos) << r.message;
  o.max_length = 0;
  EXPECT_EQ(o.validate(), "planner.max_length = 0: must be >= 1");
  EXPECT_THROW(plan_scenario("scenario2.json", "put on top", "cutting board", "plate", o), Error);
  o.max_length = 65;
  EXPECT_EQ(o.validate(), "planner.max_length = 65: must be <= 64");
  o.max_length = 3;
  o.max_plans = 0;
  EXPECT_EQ(o.validate(), "planner.max_plans = 0: must be >= 1");
}

}  // namespace
}  // namespace aploop::sec
