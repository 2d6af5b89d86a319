// Reading kenka-dako match files (docs/match-format.md): the match's own fields, and
// errors that name the field.

#include "tako/sim/Match.h"

#include <gtest/gtest.h>

namespace tako::sim {
namespace {

json::Json duel() {
  return json::Json::parse(R"({
    "name": "t", "time_limit_s": 60, "environment": "flat-field",
    "rules": {"ground_is_out": false, "points_per_cut": 50},
    "kites": [
      {"name": "red", "kite": "rectangle", "line": "bidoro", "pilot": {"type": "ai", "difficulty": 0.9}},
      {"kite": "diamond", "hand": [0, 1.5, 6], "pilot": {"type": "player"}}
    ]})");
}

TEST(MatchParse, ReadsTheMatchAndItsScenario) {
  auto m = parseMatch(duel(), "duel.json");
  ASSERT_TRUE(m.ok()) << m.error().describe();
  EXPECT_DOUBLE_EQ(m->scenario.durationS, 60.0);
  ASSERT_EQ(m->kites.size(), 2u);
  ASSERT_EQ(m->scenario.kites.size(), 2u);
  EXPECT_EQ(m->kites[0].name, "red");
  EXPECT_EQ(m->kites[0].line, LineType::Bidoro);
  EXPECT_EQ(m->kites[0].pilot.kind, PilotDef::Kind::Ai);
  EXPECT_DOUBLE_EQ(m->kites[0].pilot.difficulty, 0.9);
  EXPECT_EQ(m->kites[1].name, "kite 2");
  EXPECT_EQ(m->kites[1].line, LineType::Cotton);
  EXPECT_EQ(m->kites[1].pilot.kind, PilotDef::Kind::Player);
  EXPECT_DOUBLE_EQ(m->scenario.kites[1].handM.z(), 6.0);
  EXPECT_FALSE(m->rules.groundIsOut);
  EXPECT_DOUBLE_EQ(m->rules.pointsPerCut, 50.0);
  EXPECT_TRUE(isMatchDocument(duel()));
}

TEST(MatchParse, ErrorsNameTheField) {
  auto expectError = [](json::Json doc, const std::string& field) {
    auto m = parseMatch(doc, "duel.json");
    ASSERT_FALSE(m.ok()) << field;
    EXPECT_NE(m.error().describe().find(field), std::string::npos) << m.error().describe();
  };
  json::Json d = duel();
  d["kites"][0]["line"] = "steel";
  expectError(d, "kites[0].line");
  d = duel();
  d["kites"][1]["pilot"]["difficulty"] = 2.0;
  expectError(d, "kites[1].pilot.difficulty");
  d = duel();
  d["kites"].erase(1);
  expectError(d, "kites");
  d = duel();
  d["rules"]["sudden_death"] = true;
  expectError(d, "rules.sudden_death");
  d = duel();
  d["duration_s"] = 10;
  expectError(d, "duration_s");
  d = duel();
  d.erase("time_limit_s");
  expectError(d, "time_limit_s");
  d = duel();
  for (int i = 0; i < 5; ++i) d["kites"].push_back(d["kites"][0]);
  expectError(d, "kites");
}

TEST(MatchParse, LineTypesWearAsDocumented) {
  // docs/kenka.md: bidoro abrades ten times as hard as cotton and is the tougher line.
  EXPECT_DOUBLE_EQ(lineMaterial(LineType::Bidoro).abrasiveness, 10.0 * lineMaterial(LineType::Cotton).abrasiveness);
  EXPECT_GT(lineMaterial(LineType::Bidoro).cutStrengthNm, lineMaterial(LineType::Cotton).cutStrengthNm);
}

}  // namespace
}  // namespace tako::sim
