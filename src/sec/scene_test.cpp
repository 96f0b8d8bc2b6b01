#include "aploop/sec/scene.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/sec/dot.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/structure.hpp"
#include "scenario_test_data.hpp"

namespace aploop::sec {
namespace {

using test::kScenarioDir;

std::string error_of(const std::string& text) {
  try {
    (void)parse_scene(text, "bad.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, LoadsScenarioWithSupportsAndAbsentContent) {
  const Scene s = load_scene(kScenarioDir + "scenario3.json");
  ASSERT_EQ(s.size(), 5u);
  const auto bottle = *s.find("bottle");
  const auto sauce = *s.find("sauce");
  EXPECT_FALSE(s.present(sauce));
  EXPECT_EQ(s.content(bottle), static_cast<int>(sauce));
  EXPECT_EQ(s.rel(bottle, sauce), Rel::kA);
  EXPECT_EQ(s.support(*s.find("red apple")), static_cast<int>(*s.find("bowl")));
  EXPECT_EQ(sem_row(s, 1), "T 1 T N A");
}

// Deep nesting crashed `aploop scene` (nlohmann dumps values recursively);
// it must be refused while parsing, wherever it sits.
TEST(Scene, DeeplyNestedJsonIsRefusedWherever) {
  const std::string deep = std::string(100'000, '[') + std::string(100'000, ']');
  for (
      const std::string& text : {
          R"({"format": "aploop.scene/1", "objects": [{"id": 0, "name": "t", "properties": {"p": )" +
              deep + "}}]}",
          R"({"format": "aploop.scene/1", "objects": [{"id": 0, "name": "t", "on": )" + deep +
              "}]}",
          R"({"format": "aploop.scene/1", "objects": [{"id": 0, "name": "t"}], "sem": [[)" + deep +
              "]]}",
          R"({"format": "aploop.scene/1", "objects": [{"id": 0, "name": "t"}], "touching": [)" +
              deep + "]}",
      }) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("bad.json: JSON nested deeper than 64"), std::string::npos) << e;
  }
}

TEST(Scene, IdsBeyondIntAreNamedNotWrapped) {
  const std::string e =
      error_of(R"({"format": "aploop.scene/1", "objects": [{"id": 4294967296, "name": "table"}]})");
  EXPECT_NE(e.find("objects[0]: 'id': must be an integer in [0, 2147483647], got 4294967296"),
            std::string::npos)
      << e;
  const std::string r = error_of(
      R"({"format": "aploop.scene/1", "objects": [{"id": 1, "name": "table", "kinds": ["global support"]}, {"id": 2, "name": "cup", "on": 4294967297}]})");
  EXPECT_NE(r.find("object id: must be an integer"), std::string::npos) << r;
}

TEST(Scene, MoreObjectsThanTheLimitAreRefused) {
  std::string text = R"({"format": "aploop.scene/1", "objects": [)";
  for (std::size_t k = 0; k <= kMaxSceneObjects; ++k) {
    text += (k ? "," : "") + std::string(R"({"id": )") + std::to_string(k) + R"(, "name": "o)" +
            std::to_string(k) + R"("})";
  }
  text += "]}";
  const std::string e = error_of(text);
  EXPECT_NE(e.find("bad.json: " + std::to_string(kMaxSceneObjects + 1) +
                   " objects; a scene holds at most " + std::to_string(kMaxSceneObjects)),
            std::string::npos)
      << e;
}

TEST(Scene, JsonRoundTripKeepsState) {
  const Scene s = load_scene(kScenarioDir + "scenario4.json");
  const Scene t = parse_scene(scene_to_json(s), "roundtrip");
  EXPECT_TRUE(s.same_state(t));
  EXPECT_EQ(s.state_hash(), t.state_hash());
  EXPECT_EQ(t.name(5), "knife");
}

TEST(Scene, SpecExampleDecomposesIntoThreeShapes) {
  // The SEM example of the spec: a table 0; 1 and 2 on 0; 3 on 1 and 2
  // (rests on 1); 4 and 5 on 0. Here 2 also touches 4 to get a shape 2.
  const Scene s = parse_scene(R"({"format": "aploop.scene/1",
    "objects": [{"id": 0, "name": "t", "kinds": ["support"]}, {"id": 1, "name": "a", "on": 0},
                {"id": 2, "name": "b", "on": 0}, {"id": 3, "name": "c", "on": 1},
                {"id": 4, "name": "d", "on": 0}],
    "touching": [["t","a"],["t","b"],["a","c"],["b","c"],["t","d"],["b","d"]]})",
                              "example");
  const auto around_a = decompose(s, 1);
  ASSERT_EQ(around_a.size(), 2u);
  EXPECT_EQ(around_a[0].shape, 1);
  EXPECT_EQ(around_a[1].shape, 3);  // c rests on a
  const auto around_b = decompose(s, 2);
  ASSERT_EQ(around_b.size(), 3u);
  EXPECT_EQ(around_b[1].shape, 2);  // c touches b but rests on a
  EXPECT_EQ(around_b[2].shape, 2);  // d next to b
  EXPECT_TRUE(summarize(s, 4).neighbour);
  EXPECT_FALSE(summarize(s, 4).tower);
  EXPECT_EQ(tower_above(s, 0).size(), 4u);
}

TEST(Scene, RejectsBadInputWithOneLineNamingTheProblem) {
  const std::string head = R"({"format": "aploop.scene/1", "objects": [
      {"id": 0, "name": "table", "kinds": ["support"]}, {"id": 1, "name": "cup", "on": "table"}],)";
  EXPECT_NE(error_of("{").find("bad.json: malformed JSON"), std::string::npos);
  // Found by the fuzzer: a number literal that overflows a double.
  EXPECT_NE(error_of("111111111111111111E11111111111111111111").find("malformed JSON"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("sem": ["0 T", "N 1"]})").find("not symmetric at 'cup'-'table'"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("sem": ["0 T", "T 7"]})").find("diagonal must hold"),
            std::string::npos);
  EXPECT_NE(
      error_of(head + R"("sem": ["0 N", "N 1"]})").find("'cup' rests on 'table' but does not"),
      std::string::npos);
  EXPECT_NE(error_of(head + R"("sem": ["0 X", "X 1"]})").find("'X' is not T, N or A"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("touching": [["cup", "mug"]]})").find("unknown object 'mug'"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("sem": ["0 T", "T 1"], "colour": 1})").find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "aploop.scene/9", "objects": []})").find("unsupported format"),
            std::string::npos);
  // A support cycle: a on b, b on a, both touching, no global support below.
  const auto cycle = error_of(R"({"format": "aploop.scene/1", "objects": [
      {"id": 0, "name": "table", "kinds": ["support"]},
      {"id": 1, "name": "a", "on": "b"}, {"id": 2, "name": "b", "on": "a"}],
      "touching": [["a", "b"]]})");
  EXPECT_NE(cycle.find("support cycle"), std::string::npos) << cycle;
  const auto vec = error_of(head + R"("sem": ["0 T", "T 1"],
      "esec": [{"from": "table", "to": "cup", "vectors": [[0, 0, 2]]}]})");
  EXPECT_NE(vec.find("not of unit length"), std::string::npos) << vec;
  for (const auto& msg : {cycle, vec}) EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(Scene, AddingAnObjectKeepsCopiesIndependent) {
  Scene a = load_scene(kScenarioDir + "scenario1.json");
  Scene b = a;
  ObjectInfo info;
  info.id = 9;
  info.name = "piece";
  b.add_object(info);
  EXPECT_EQ(a.size(), 4u);
  EXPECT_EQ(b.size(), 5u);
  EXPECT_FALSE(a.find("piece").has_value());
  EXPECT_EQ(b.rel(4, 1), Rel::kN);
  EXPECT_EQ(b.rel(0, 1), Rel::kT);
  EXPECT_FALSE(a.same_state(b));
}

TEST(Scene, DotExportShowsSupportsAndAbsentObjects) {
  const auto dot = scene_to_dot(load_scene(kScenarioDir + "scenario3.json"), "scenario 3");
  EXPECT_NE(dot.find("graph scene {"), std::string::npos);
  EXPECT_NE(dot.find("n2 -- n1 [dir=forward, penwidth=2, label=\"on\"]"), std::string::npos);
  EXPECT_NE(dot.find("dashed"), std::string::npos);  // the hidden sauce
  EXPECT_NE(dot.find("label=\"inside\""), std::string::npos);
}

}  // namespace
}  // namespace aploop::sec
