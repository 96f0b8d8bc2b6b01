#include "aploop/sec/chain.hpp"

#include <gtest/gtest.h>

#include "aploop/sec/scene_json.hpp"
#include "scenario_test_data.hpp"

namespace aploop::sec {
namespace {

using test::kScenarioDir;

using test::bind;

TEST(Chain, PickAndPlaceHasFiveKeyframes) {
  // The spec: pick and place of an apple from a plate to the table has five
  // keyframes (hand free; touches apple; apple lifted; on the table; released).
  const Scene s = parse_scene(R"({"format": "aploop.scene/1", "objects": [
      {"id": 0, "name": "table", "kinds": ["support"]}, {"id": 1, "name": "plate", "on": 0},
      {"id": 2, "name": "apple", "on": 1}], "touching": [[0, 1], [1, 2]]})",
                              "pnp");
  const Sec sec = action_sec(s, Ontology::builtin().get("put on top"), bind(s, "apple", "table"));
  EXPECT_EQ(sec.length(), 5u);
  std::vector<std::string> rows;
  for (const auto& r : compressed_rows(sec)) rows.push_back(row_text(sec, r));
  EXPECT_EQ(rows, (std::vector<std::string>{"table - apple: N T", "plate - apple: T N",
                                            "apple - hand: N T N"}));
  EXPECT_EQ(derivative(compressed_rows(sec)[2]), (std::vector<std::string>{"NT", "TN"}));
}

TEST(Chain, FramesWithoutChangesAreNotKeyframesAndMissingObjectsAreAbsent) {
  const Scene s = load_scene(kScenarioDir + "scenario4.json");
  const auto& cut = Ontology::builtin().get("cut");
  const Sec sec = action_sec(s, cut, bind(s, "cucumber", "knife"));
  // The piece is A until the cut, then T with the cucumber.
  bool saw_piece = false;
  for (const auto& r : compressed_rows(sec)) {
    if (row_text(sec, r) == "cucumber - cucumber piece: A T") saw_piece = true;
  }
  EXPECT_TRUE(saw_piece);
  std::vector<Scene> frames{s, s, s};
  const Sec still = build_sec(frames, {10, 11, 12});
  EXPECT_EQ(still.length(), 1u);
  EXPECT_EQ(still.keyframes, (std::vector<int>{10}));
}

TEST(Chain, SimilarityRecognisesTheAction) {
  const Scene s2 = load_scene(kScenarioDir + "scenario2.json");
  const Scene s1 = load_scene(kScenarioDir + "scenario1.json");
  const auto& ont = Ontology::builtin();
  // Templates from scenario 1; the observation from scenario 2.
  const Sec observed = action_sec(s2, ont.get("put on top"), bind(s2, "red apple", "plate"));
  const Sec pnp = action_sec(s1, ont.get("put on top"), bind(s1, "red apple", "green apple"));
  const Sec push = action_sec(s1, ont.get("push together"), bind(s1, "red apple", "pedestal"));
  const Sec poke = action_sec(s1, ont.get("poke"), bind(s1, "red apple"));
  const auto a = sec_similarity(observed, pnp);
  const auto b = sec_similarity(observed, push);
  const auto c = sec_similarity(observed, poke);
  EXPECT_DOUBLE_EQ(a.total, 100.0);
  EXPECT_GT(a.total, b.total);
  EXPECT_GT(b.total, c.total);
  EXPECT_DOUBLE_EQ(sec_similarity(pnp, pnp).total, 100.0);
  // Pushing and scratching have identical SECs (spec): similarity 100 %.
  const Sec scratch = action_sec(s1, ont.get("scratch"), bind(s1, "red apple"));
  EXPECT_DOUBLE_EQ(sec_similarity(poke, scratch).total, 100.0);
  // Symmetric measure.
  EXPECT_DOUBLE_EQ(sec_similarity(push, observed).total, b.total);
}

}  // namespace
}  // namespace aploop::sec
