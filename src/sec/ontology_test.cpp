#include "aploop/sec/ontology.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "aploop/core/error.hpp"

namespace aploop::sec {
namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kOnt = slurp(std::string(APLOOP_SOURCE_DIR) + "/data/sec/ontology.json");
const std::string kEff = slurp(std::string(APLOOP_SOURCE_DIR) + "/data/sec/effects.json");

std::string error_of(const std::string& ont, const std::string& eff) {
  try {
    (void)Ontology::parse(ont, "ontology.json", eff, "effects.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST(Ontology, ShipsThirtyActionsPlusLoadActionsWithSpecTables) {
  const auto& ont = Ontology::builtin();
  ASSERT_EQ(ont.actions().size(), 33u);
  for (int k = 0; k < 33; ++k) EXPECT_EQ(ont.actions()[k].number, k + 1);
  const auto& cut = ont.get("cut");
  EXPECT_TRUE(cut.has_secondary);
  EXPECT_EQ(cut.pre_main, (ShapeCells{Cell::kAllowed, Cell::kForbidden, Cell::kForbidden}));
  EXPECT_EQ(cut.pre_second, (ShapeCells{Cell::kAllowed, Cell::kAllowed, Cell::kForbidden}));
  EXPECT_EQ(cut.post, (ShapeCells{Cell::kForbidden, Cell::kAllowed, Cell::kForbidden}));
  EXPECT_TRUE(cut.changes_structure);
  EXPECT_FALSE(cut.knowledge.empty());
  const auto& stir = ont.get("stir");
  EXPECT_EQ(stir.pre_main, (ShapeCells{Cell::kForbidden, Cell::kAllowed, Cell::kForbidden}));
  EXPECT_FALSE(stir.changes_structure);
  EXPECT_EQ(&ont.get("pick and place"), &ont.get("put on top"));  // alias
  EXPECT_EQ(ont.get("push apart").number, 27);
  EXPECT_TRUE(ont.get("push apart").has_primary);
  EXPECT_EQ(ont.get("pour").effect.events.size(), 5u);
  int structural = 0;
  for (const auto& a : ont.actions()) structural += a.changes_structure ? 1 : 0;
  EXPECT_EQ(structural, 17);
}

TEST(Ontology, UnknownActionListsTheKnownOnes) {
  try {
    (void)Ontology::builtin().get("teleport");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown action 'teleport'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'put on top'"), std::string::npos);
  }
}

TEST(Ontology, RejectsContradictoryOrIncompleteData) {
  EXPECT_EQ(error_of(kOnt, kEff), "");
  EXPECT_NE(error_of(kOnt, replaced(kEff, "\"stir\"", "\"stirr\"")).find("'stirr': unknown action"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kOnt, "\"pre_main\": \"xyx\"", "\"pre_main\": \"xy\""), kEff)
                .find("must have 3 cells"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kOnt, "\"pre_main\": \"yxx\", \"pre_second\": \"yyx\"",
                              "\"pre_second\": \"yyx\""),
                     kEff)
                .find("missing 'pre_main'"),
            std::string::npos);
  // The flag says "changes structure" but the effect only involves the hand.
  const auto flag = error_of(
      replaced(kOnt,
               "\"name\": \"poke\", \"type\": 1, \"goal\": \"r\", \"category\": \"with main "
               "support\", \"roles\": [\"main\"], \"pre_main\": \"yyy\", \"pre_second\": "
               "\"nnn\", \"post\": \"yyy\", \"changes_structure\": false",
               "\"name\": \"poke\", \"type\": 1, \"goal\": \"r\", \"category\": \"with main "
               "support\", \"roles\": [\"main\"], \"pre_main\": \"yyy\", \"pre_second\": "
               "\"nnn\", \"post\": \"yyy\", \"changes_structure\": true"),
      kEff);
  EXPECT_NE(flag.find("action 'poke': 'changes_structure' is true"), std::string::npos) << flag;
  // An effect that uses a role the action does not have.
  const auto role = error_of(kOnt, replaced(kEff,
                                            "{\"op\": \"touch\", \"a\": \"main\", \"b\": "
                                            "\"secondary\"}, {\"op\": \"release\"",
                                            "{\"op\": \"touch\", \"a\": \"main\", \"b\": "
                                            "\"primary\"}, {\"op\": \"release\""));
  EXPECT_NE(role.find("has no primary object"), std::string::npos) << role;
  // A lifted object that is never put down again.
  const auto lifted = error_of(
      kOnt,
      replaced(kEff, "{\"op\": \"place\", \"object\": \"main\", \"on\": \"secondary\"}, ", ""));
  EXPECT_NE(lifted.find("lifted but never placed"), std::string::npos) << lifted;
  const auto missing = error_of(kOnt, replaced(kEff, "\"punch\":", "\"punch-x\":"));
  EXPECT_NE(missing.find("unknown action"), std::string::npos) << missing;
}

}  // namespace
}  // namespace aploop::sec
