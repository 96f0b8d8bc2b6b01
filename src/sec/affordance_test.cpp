#include "aploop/sec/affordance.hpp"

#include <gtest/gtest.h>

#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/simulate.hpp"
#include "scenario_test_data.hpp"

namespace aploop::sec {
namespace {

using test::kScenarioDir;

using test::bind;

TEST(Affordance, Scenario2BoardCarriesTwoTowers) {
  const Scene s = load_scene(kScenarioDir + "scenario2.json");
  const auto& ont = Ontology::builtin();
  const auto r = check_action(s, ont.get("put on top"), bind(s, "cutting board", "plate"));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.layer, 2);
  EXPECT_NE(r.reason.find("'cutting board'-'red apple' has shape 3"), std::string::npos)
      << r.reason;
  // The apples themselves can go anywhere free.
  EXPECT_TRUE(check_action(s, ont.get("put on top"), bind(s, "red apple", "table")).ok);
  EXPECT_TRUE(check_action(s, ont.get("put on top"), bind(s, "red apple", "plate")).ok);
  // Layer 1: the apple already rests on the board.
  const auto again = check_action(s, ont.get("put on top"), bind(s, "red apple", "cutting board"));
  EXPECT_FALSE(again.ok);
  EXPECT_EQ(again.layer, 1);
}

TEST(Affordance, Scenario1PushTogetherHoldsAndYieldsShape2) {
  const Scene s = load_scene(kScenarioDir + "scenario1.json");
  const auto& a = Ontology::builtin().get("push together");
  const auto b = bind(s, "red apple", "pedestal");
  ASSERT_TRUE(check_action(s, a, b).ok);
  const auto sim = simulate(s, a, b);
  const auto after = summarize(sim.after, b.main);
  EXPECT_FALSE(after.alone);
  EXPECT_TRUE(after.neighbour);  // the spec: "afterwards main shows shape 2"
  EXPECT_EQ(sim.sec_length, 3);  // hand N→T, apple–pedestal N→T, hand T→N
  // Pushing it together again is not afforded: main is no longer alone.
  EXPECT_FALSE(check_action(sim.after, a, b).ok);
}

TEST(Affordance, RolesAreChecked) {
  const Scene s = load_scene(kScenarioDir + "scenario1.json");
  const auto& ont = Ontology::builtin();
  auto r = check_action(s, ont.get("put on top"), bind(s, "red apple"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("needs a secondary object"), std::string::npos);
  r = check_action(s, ont.get("push"), bind(s, "table"));
  EXPECT_NE(r.reason.find("global support"), std::string::npos);
  r = check_action(s, ont.get("push apart"), bind(s, "red apple", "green apple", true));
  EXPECT_EQ(r.layer, 1);  // not touching
  r = check_action(s, ont.get("push apart"), bind(s, "green apple", "pedestal", true));
  EXPECT_TRUE(r.ok) << r.reason;
}

TEST(Affordance, TableForScenario3ListsCandidatesAndKnowledge) {
  const Scene s = load_scene(kScenarioDir + "scenario3.json");
  const auto& ont = Ontology::builtin();
  const auto rows = afford_all(s, ont, *s.find("bottle"), std::nullopt, std::nullopt);
  ASSERT_EQ(rows.size(), ont.actions().size());
  auto row = [&](const std::string& name) -> const AffordanceRow& {
    for (const auto& r : rows) {
      if (r.action->name == name) return r;
    }
    throw std::runtime_error(name);
  };
  EXPECT_EQ(row("pour").verdict, AffordanceRow::Verdict::kAllowed);
  // The bowl carries the apple (a tower) and the bottle stands on the table
  // (not N at the start): only the apple is left. That pouring into an apple
  // is silly is high-level knowledge the SEC level does not have.
  EXPECT_EQ(row("pour").candidates, (std::vector<std::string>{"red apple"}));
  EXPECT_EQ(row("push apart").verdict, AffordanceRow::Verdict::kNotAllowed);
  EXPECT_EQ(row("lever").verdict, AffordanceRow::Verdict::kNeedsKnowledge);
  EXPECT_EQ(row("pipette").verdict, AffordanceRow::Verdict::kNotAllowed);  // already full
  const auto grasp = row("grasp").primitives;
  ASSERT_EQ(grasp.size(), 2u);
  EXPECT_EQ(grasp[1], "grasp(bottle)");
}

TEST(Affordance, ApproachDirectionComesFromEsecVectors) {
  // The spec's ESEC example: table 0, main 1 on it, hand-side blocked by a
  // neighbour toward -x.
  Scene s = load_scene(kScenarioDir + "scenario1.json");
  s.set_vectors(3, 0, {Eigen::Vector3d(0, 0, -1)});
  s.set_vectors(3, 2, {Eigen::Vector3d(-0.6, 0, -0.8)});
  const auto d = approach_direction(s, 3);
  EXPECT_NEAR(d.norm(), 1.0, 1e-9);
  EXPECT_GT(d.z(), 0.8);  // from above
  EXPECT_GT(d.x(), 0.0);  // away from the blocked side
  const auto p = instantiate_primitives(s, Ontology::builtin().get("push"), bind(s, "red apple"));
  EXPECT_NE(p[0].find("[approach"), std::string::npos);
}

}  // namespace
}  // namespace aploop::sec
