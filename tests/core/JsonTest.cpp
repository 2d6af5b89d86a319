#include "tako/core/Json.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace tako::json {
namespace {

struct WindDef {
  double speedMps = 6.0;
  double directionDeg = 0.0;
};

struct TestDef {
  std::string name;
  double durationS = 0.0;
  std::int64_t count = 1;
  bool enabled = false;
  Vec3 hand = Vec3::Zero();
  WindDef wind;
  enum class Mode { Hold, Pull } mode = Mode::Hold;
  std::vector<double> values;
};

Status read(const std::string& text, TestDef& def) {
  auto doc = parseText(text, "test.json");
  if (!doc.ok()) return doc.error();
  Reader reader(*doc, "test.json");
  auto o = reader.root();
  if (o) {
    o->string("name", def.name);
    o->number("duration_s", def.durationS, Range::above(0.0));
    o->optInteger("count", def.count, 1, 10);
    o->optBoolean("enabled", def.enabled);
    o->optVec3("hand", def.hand);
    o->enumeration("mode", def.mode, {{"hold", TestDef::Mode::Hold}, {"pull", TestDef::Mode::Pull}}, false);
    if (auto w = o->optObject("wind")) {
      w->optNumber("speed_mps", def.wind.speedMps, Range::between(0.0, 60.0));
      w->optNumber("direction_deg", def.wind.directionDeg, Range::between(-360.0, 360.0));
    }
    o->array(
        "values",
        [&](const Value& v, std::size_t) {
          if (auto x = v.asNumber(Range::atLeast(0.0))) def.values.push_back(*x);
        },
        0, false);
  }
  return reader.finish();
}

Error readError(const std::string& text) {
  TestDef def;
  Status s = read(text, def);
  EXPECT_FALSE(s.ok()) << "expected an error for: " << text;
  return s.ok() ? Error{} : s.error();
}

TEST(Json, ReadsAGoodFile) {
  TestDef def;
  Status s = read(R"({"name": "a", "duration_s": 2.5, "count": 3, "enabled": true, "hand": [1, 2, 3],
                      "mode": "pull", "wind": {"speed_mps": 8}, "values": [1, 2]})",
                  def);
  ASSERT_TRUE(s.ok()) << s.error().describe();
  EXPECT_EQ(def.name, "a");
  EXPECT_DOUBLE_EQ(def.durationS, 2.5);
  EXPECT_EQ(def.count, 3);
  EXPECT_TRUE(def.enabled);
  EXPECT_EQ(def.hand, Vec3(1, 2, 3));
  EXPECT_EQ(def.mode, TestDef::Mode::Pull);
  EXPECT_DOUBLE_EQ(def.wind.speedMps, 8.0);
  EXPECT_DOUBLE_EQ(def.wind.directionDeg, 0.0);  // default kept where the file is silent
  EXPECT_EQ(def.values.size(), 2u);
}

TEST(Json, UnknownFieldIsNamedWithASuggestion) {
  Error e = readError(R"({"name": "a", "duration_s": 1, "wind": {"speed_mph": 8}})");
  EXPECT_EQ(e.file, "test.json");
  EXPECT_EQ(e.field, "wind.speed_mph");
  EXPECT_NE(e.message.find("unknown field"), std::string::npos);
  EXPECT_NE(e.message.find("did you mean \"speed_mps\""), std::string::npos) << e.message;
}

TEST(Json, WrongTypeIsNamed) {
  Error e = readError(R"({"name": "a", "duration_s": "long"})");
  EXPECT_EQ(e.field, "duration_s");
  EXPECT_NE(e.message.find("expected a number > 0"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("a string (\"long\")"), std::string::npos) << e.message;
}

TEST(Json, OutOfRangeIsNamed) {
  Error e = readError(R"({"name": "a", "duration_s": 1, "wind": {"speed_mps": 99}})");
  EXPECT_EQ(e.field, "wind.speed_mps");
  EXPECT_NE(e.message.find("[0, 60]"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("99"), std::string::npos) << e.message;
}

TEST(Json, MissingRequiredFieldIsNamed) {
  Error e = readError(R"({"name": "a"})");
  EXPECT_EQ(e.field, "duration_s");
  EXPECT_NE(e.message.find("missing required field"), std::string::npos);
}

TEST(Json, ArrayItemsHaveIndexedPaths) {
  Error e = readError(R"({"name": "a", "duration_s": 1, "values": [1, -2]})");
  EXPECT_EQ(e.field, "values[1]");
}

TEST(Json, NonIntegerCountIsRejected) {
  Error e = readError(R"({"name": "a", "duration_s": 1, "count": 2.5})");
  EXPECT_EQ(e.field, "count");
  EXPECT_NE(e.message.find("whole number"), std::string::npos);
}

TEST(Json, BadEnumListsTheOptions) {
  Error e = readError(R"({"name": "a", "duration_s": 1, "mode": "yank"})");
  EXPECT_EQ(e.field, "mode");
  EXPECT_NE(e.message.find("\"hold\", \"pull\""), std::string::npos) << e.message;
}

TEST(Json, InvalidJsonGivesLineAndColumn) {
  Error e = readError("{\n  \"name\": \"a\",\n  \"duration_s\": 1,,\n}");
  EXPECT_EQ(e.file, "test.json");
  EXPECT_NE(e.message.find("invalid JSON at line 3"), std::string::npos) << e.message;
}

TEST(Json, NaNIsRejectedAndNamesTheField) {
  Error e = readError("{\"name\": \"a\", \"duration_s\": NaN}");
  EXPECT_EQ(e.field, "duration_s");
  EXPECT_NE(e.message.find("expected a finite number, got NaN"), std::string::npos) << e.message;
  Error inf = readError("{\"name\": \"a\", \"wind\": {\"speed_mps\": -Infinity}}");
  EXPECT_EQ(inf.field, "speed_mps");
}

TEST(Json, OverflowingNumberIsNotFinite) {
  Error e = readError(R"({"name": "a", "duration_s": 1e999})");
  EXPECT_EQ(e.field, "duration_s");
}

TEST(Json, DuplicateFieldIsRejected) {
  Error e = readError(R"({"name": "a", "duration_s": 1, "wind": {"speed_mps": 3, "speed_mps": 4}})");
  EXPECT_EQ(e.field, "wind.speed_mps");
  EXPECT_NE(e.message.find("more than once"), std::string::npos);
}

TEST(Json, TopLevelMustBeAnObject) {
  Error e = readError("[1, 2]");
  EXPECT_NE(e.message.find("top level"), std::string::npos);
}

TEST(Json, SeveralErrorsAreCounted) {
  Error e = readError(R"({"duration_s": -1, "bogus": 1})");
  EXPECT_NE(e.message.find("more error(s)"), std::string::npos) << e.message;
}

TEST(Json, MissingFileIsNamed) {
  auto r = parseFile("/nonexistent/dir/scenario.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "/nonexistent/dir/scenario.json");
  EXPECT_NE(r.error().message.find("file not found"), std::string::npos);
}

TEST(Json, ReadsAFileFromDisk) {
  const auto path = std::filesystem::temp_directory_path() / ("tako_json_test-" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream out(path);
    out << R"({"name": "disk", "duration_s": 3})";
  }
  auto doc = parseFile(path);
  ASSERT_TRUE(doc.ok()) << doc.error().describe();
  EXPECT_EQ((*doc)["name"], "disk");
  std::filesystem::remove(path);
}

TEST(Json, EmbeddedReaderPrefixesPaths) {
  auto doc = parseText(R"({"kites": [{"kite": {"mass_kg": -1}}]})", "scenario.json");
  ASSERT_TRUE(doc.ok());
  Reader reader((*doc)["kites"][0]["kite"], "scenario.json", "kites[0].kite");
  auto o = reader.root();
  ASSERT_TRUE(o.has_value());
  double mass = 0;
  o->number("mass_kg", mass, Range::above(0));
  Status s = reader.finish();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().field, "kites[0].kite.mass_kg");
}

TEST(JsonRange, Describes) {
  EXPECT_EQ(Range::above(0).describe(), "a number > 0");
  EXPECT_EQ(Range::atLeast(1).describe(), "a number >= 1");
  EXPECT_EQ(Range::between(0, 1).describe(), "a number in [0, 1]");
  EXPECT_EQ(Range::any().describe(), "a finite number");
  EXPECT_FALSE(Range::above(0).contains(0));
  EXPECT_TRUE(Range::atLeast(0).contains(0));
}

}  // namespace
}  // namespace tako::json
