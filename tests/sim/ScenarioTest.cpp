#include "tako/sim/Scenario.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace tako::sim {
namespace {

Result<ScenarioDef> parse(const std::string& text) {
  auto doc = json::parseText(text, "bad.json");
  if (!doc.ok()) return doc.error();
  return parseScenario(*doc, "bad.json");
}

Error errorOf(const std::string& text) {
  auto r = parse(text);
  EXPECT_FALSE(r.ok()) << "expected an error for " << text;
  return r.ok() ? Error{} : r.error();
}

const char* kGood = R"({
  "name": "good", "duration_s": 20, "dt_s": 0.002, "seed": 7, "wind_substeps": 5,
  "environment": "hill",
  "wind": {"speed_mps": 8, "direction_deg": 10, "gust_amplitude": 0.2, "gust_time_scale_s": 3},
  "kites": [
    {"kite": "rectangle", "line_length_m": 40, "hand": [0, 1.2, 0],
     "launch": {"elevation_deg": 40, "azimuth_deg": 10, "roll_deg": -5, "angle_of_attack_deg": 25},
     "control": [{"type": "pull", "velocity_mps": [-1, 0, 0], "start_s": 5, "duration_s": 3},
                 {"type": "reel", "rate_mps": 0.5, "start_s": 10}]},
    {"kite": {"name": "custom"}, "control": "hold"}
  ]
})";

TEST(Scenario, ReadsEveryField) {
  auto r = parse(kGood);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const ScenarioDef& s = *r;
  EXPECT_EQ(s.name, "good");
  EXPECT_DOUBLE_EQ(s.durationS, 20.0);
  EXPECT_DOUBLE_EQ(s.dtS, 0.002);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.windSubsteps, 5);
  EXPECT_EQ(s.environment.name, "hill");
  EXPECT_DOUBLE_EQ(*s.wind.speedMps, 8.0);
  EXPECT_DOUBLE_EQ(*s.wind.gustTimeScaleS, 3.0);
  ASSERT_EQ(s.kites.size(), 2u);
  EXPECT_EQ(s.kites[0].kite.name, "rectangle");
  EXPECT_DOUBLE_EQ(s.kites[0].lineLengthM, 40.0);
  ASSERT_EQ(s.kites[0].controls.size(), 2u);
  EXPECT_EQ(s.kites[0].controls[0].kind, ControlDef::Kind::Pull);
  EXPECT_EQ(s.kites[0].controls[1].kind, ControlDef::Kind::Reel);
  EXPECT_DOUBLE_EQ(s.kites[0].launch.elevationDeg, 40.0);
  EXPECT_DOUBLE_EQ(s.kites[0].launch.azimuthDeg, 10.0);
  EXPECT_DOUBLE_EQ(s.kites[0].launch.rollDeg, -5.0);
  EXPECT_DOUBLE_EQ(s.kites[1].launch.elevationDeg, 30.0);  // default
  EXPECT_TRUE(s.kites[1].kite.isInline());
  EXPECT_EQ(s.kites[1].kite.fieldPath, "kites[1].kite");
  EXPECT_EQ(s.kites[1].kite.inlineObject["name"], "custom");
}

TEST(Scenario, DefaultsWhereTheFileIsSilent) {
  auto r = parse(R"({"name": "min", "duration_s": 1, "environment": "flat-field"})");
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_DOUBLE_EQ(r->dtS, 0.001);
  EXPECT_EQ(r->windSubsteps, 10);
  EXPECT_FALSE(r->wind.speedMps.has_value());
  EXPECT_TRUE(r->kites.empty());
}

TEST(Scenario, UnknownFieldNamesFileAndPath) {
  Error e = errorOf(R"({"name": "x", "duration_s": 1, "environment": "flat-field",
                        "kites": [{"kite": "rectangle", "line_lenght_m": 30}]})");
  EXPECT_EQ(e.file, "bad.json");
  EXPECT_EQ(e.field, "kites[0].line_lenght_m");
  EXPECT_NE(e.message.find("did you mean \"line_length_m\""), std::string::npos) << e.message;
}

TEST(Scenario, WrongTypeNamesTheField) {
  Error e = errorOf(R"({"name": "x", "duration_s": 1, "environment": "flat-field", "wind": {"speed_mps": "fast"}})");
  EXPECT_EQ(e.field, "wind.speed_mps");
  EXPECT_NE(e.message.find("a string (\"fast\")"), std::string::npos) << e.message;
}

TEST(Scenario, OutOfRangeNamesTheFieldAndTheRange) {
  Error e = errorOf(R"({"name": "x", "duration_s": 1, "dt_s": 0.5, "environment": "flat-field"})");
  EXPECT_EQ(e.field, "dt_s");
  EXPECT_NE(e.message.find("[0.0001, 0.01]"), std::string::npos) << e.message;
  Error pull = errorOf(R"({"name": "x", "duration_s": 1, "environment": "flat-field",
      "kites": [{"kite": "rectangle", "control": {"type": "pull", "velocity_mps": [0, 0, 50]}}]})");
  EXPECT_EQ(pull.field, "kites[0].control.velocity_mps[2]");
}

TEST(Scenario, NaNNamesTheField) {
  Error e = errorOf(R"({"name": "x", "duration_s": 1, "environment": "flat-field", "wind": {"speed_mps": NaN}})");
  EXPECT_EQ(e.file, "bad.json");
  EXPECT_EQ(e.field, "speed_mps");
  EXPECT_NE(e.message.find("finite number"), std::string::npos);
}

TEST(Scenario, InvalidJsonNamesFileAndLine) {
  Error e = errorOf("{\"name\": \"x\",\n \"duration_s\": 1\n \"environment\": \"flat-field\"}");
  EXPECT_EQ(e.file, "bad.json");
  EXPECT_NE(e.message.find("line 3"), std::string::npos) << e.message;
}

TEST(Scenario, MissingFileIsNamed) {
  auto r = loadScenarioFile("/no/such/scenario.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "/no/such/scenario.json");
  EXPECT_NE(r.error().message.find("not found"), std::string::npos);
}

TEST(Scenario, MissingRequiredFieldsAreNamed) {
  Error e = errorOf(R"({"name": "x", "environment": "flat-field"})");
  EXPECT_EQ(e.field, "duration_s");
  Error env = errorOf(R"({"name": "x", "duration_s": 1})");
  EXPECT_EQ(env.field, "environment");
}

TEST(Scenario, BadControlsAreNamed) {
  Error type = errorOf(R"({"name": "x", "duration_s": 1, "environment": "flat-field",
      "kites": [{"kite": "rectangle", "control": {"type": "yank"}}]})");
  EXPECT_EQ(type.field, "kites[0].control.type");
  Error keys = errorOf(R"({"name": "x", "duration_s": 1, "environment": "flat-field",
      "kites": [{"kite": "rectangle", "control": {"type": "script",
        "keys": [{"t_s": 1, "hand": [0, 1, 0]}, {"t_s": 1, "hand": [0, 2, 0]}]}}]})");
  EXPECT_EQ(keys.field, "kites[0].control.keys[1].t_s");
  Error path = errorOf(R"({"name": "x", "duration_s": 1, "environment": "../etc/passwd"})");
  EXPECT_EQ(path.field, "environment");
}

TEST(Scenario, StepLongerThanTheRunIsRejected) {
  Error e = errorOf(R"({"name": "x", "duration_s": 0.001, "dt_s": 0.005, "environment": "flat-field"})");
  EXPECT_EQ(e.field, "dt_s");
}

TEST(Scenario, EveryShippedScenarioParses) {
  const auto dir = std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "scenarios";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    auto r = loadScenarioFile(entry.path());
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
    if (r.ok()) {
      EXPECT_EQ(r->name + ".json", entry.path().filename().string()) << "a scenario's name matches its file";
    }
    ++count;
  }
  EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace tako::sim
