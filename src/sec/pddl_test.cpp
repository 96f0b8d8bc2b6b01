#include "aploop/sec/pddl.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "aploop/sec/scene_json.hpp"
#include "scenario_test_data.hpp"

namespace aploop::sec {
namespace {

using test::kScenarioDir;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Pddl, Scenario2PlanUsesDomainActionsAndOurCosts) {
  const Scene s = load_scene(kScenarioDir + "scenario2.json");
  const auto& ont = Ontology::builtin();
  const Goal g = make_goal(s, ont, "put on top", "cutting board", "", "plate", "s2");
  const auto r = Planner(ont).plan(s, g, {});
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  const auto t = to_pddl(s, g, ont, &r.plans[0]);
  EXPECT_EQ(t.note, "");
  const auto plan = lines(t.plan);
  ASSERT_EQ(plan.size(), 4u);
  // Each apple touches only the board: lift variant 1 (one contact).
  EXPECT_EQ(plan[0], "(put_on_top-1 red_apple table cutting_board cutting_board)");
  EXPECT_EQ(plan[1], "(put_on_top-1 green_apple table cutting_board cutting_board)");
  EXPECT_EQ(plan[2], "(target-put_on_top-1 cutting_board plate table table)");
  EXPECT_EQ(plan[3], "; cost = " + std::to_string(3 * kPddlActionWeight + 12) + " (general cost)");
  for (std::size_t k = 0; k < 3; ++k) {
    const auto name = plan[k].substr(1, plan[k].find(' ') - 1);
    EXPECT_NE(t.domain.find("(:action " + name + "\n"), std::string::npos) << name;
  }
  EXPECT_NE(t.domain.find(":action-costs"), std::string::npos);
  EXPECT_NE(t.domain.find("Not exported"), std::string::npos);  // pipette
  EXPECT_NE(t.problem.find("(on red_apple cutting_board)"), std::string::npos);
  EXPECT_NE(t.problem.find("(:metric minimize (total-cost))"), std::string::npos);
  // The variant's cost is the action weight plus the SEC length 4.
  const auto at = t.domain.find("(:action put_on_top-1\n");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(t.domain.find("(increase (total-cost) 1004)", at), std::string::npos);
}

TEST(Pddl, CutSpawnsASparePieceAndPourRevealsTheContent) {
  const auto& ont = Ontology::builtin();
  const Scene s4 = load_scene(kScenarioDir + "scenario4.json");
  const Goal cut = make_goal(s4, ont, "cut", "cucumber", "", "knife", "s4");
  const auto r = Planner(ont).plan(s4, cut, {});
  const auto t = to_pddl(s4, cut, ont, &r.plans[0]);
  EXPECT_EQ(lines(t.plan)[0], "(target-cut-1 cucumber knife table holder piece1 holder)");
  EXPECT_NE(t.domain.find("(spare ?x)"), std::string::npos);
  EXPECT_NE(t.problem.find("(spare piece1)"), std::string::npos);
  const Scene s3 = load_scene(kScenarioDir + "scenario3.json");
  const Goal pour = make_goal(s3, ont, "pour", "bottle", "", "bowl", "s3");
  const auto t3 = to_pddl(s3, pour, ont, nullptr);
  const auto at = t3.domain.find("(:action pour-1\n");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(t3.domain.find("(present ?c)", at), std::string::npos);
  EXPECT_NE(t3.problem.find("(inside sauce bottle)"), std::string::npos);
  EXPECT_EQ(pddl_name("Red Apple"), "red_apple");
  EXPECT_EQ(pddl_name("3d"), "o_3d");
}

}  // namespace
}  // namespace aploop::sec
