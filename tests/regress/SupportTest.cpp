// The pieces of the regression tools that do not need a simulation: ranges, filters,
// flattening a summary, the tolerance rule, golden and tolerance files, plots.

#include "tako/regress/Golden.h"
#include "tako/regress/Support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace tako;
using namespace tako::regress;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tako-regress-support-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST(Range, InclusiveOfBothEnds) {
  auto r = parseRange("2:15:1", "--wind");
  ASSERT_TRUE(r.ok()) << r.error().describe();
  ASSERT_EQ(r->size(), 14u);
  EXPECT_DOUBLE_EQ(r->front(), 2.0);
  EXPECT_DOUBLE_EQ(r->back(), 15.0);
  // A step that does not divide the span stops at the last point below the end; 0.1
  // steps accumulate no drift past the end (0.3 is reached although 3 × 0.1 > 0.3).
  auto f = parseRange("0.1:0.3:0.1", "x");
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->size(), 3u);
  auto one = parseRange("6", "--wind");
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
}

TEST(Range, BadRangesAreNamedErrors) {
  for (const char* bad : {"15:2:1", "2:15:0", "2:15:-1", "", "a:b:c", "2:15", "2::1"}) {
    auto r = parseRange(bad, "--wind");
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().describe().find("--wind"), std::string::npos) << r.error().describe();
  }
  EXPECT_NE(parseRange("15:2:1", "--wind").error().describe().find("reversed"), std::string::npos);
  EXPECT_NE(parseRange("", "--wind").error().describe().find("empty"), std::string::npos);
  EXPECT_FALSE(parseRange("0:1000:1", "--wind").ok());  // 1001 points: more than the limit
}

TEST(Filter, CommaSeparatedShellPatterns) {
  EXPECT_TRUE(matchesFilter("steady-flight", ""));
  EXPECT_TRUE(matchesFilter("steady-flight", "steady-*"));
  EXPECT_TRUE(matchesFilter("gale", "steady-*,gale"));
  EXPECT_FALSE(matchesFilter("gale", "steady-*,calm"));
  EXPECT_FALSE(matchesFilter("steady-flight", "steady"));  // whole names only
}

TEST(Flatten, NamesEveryScalarByItsPath) {
  auto doc = json::parseText(R"({"a": 1, "kites": [{"p": [1, 2, 3], "s": "flying"}], "n": null})", "t");
  ASSERT_TRUE(doc.ok());
  FlatJson flat = flatten(*doc);
  ASSERT_EQ(flat.size(), 6u);
  EXPECT_EQ(flat[1].first, "kites[0].p[0]");
  EXPECT_EQ(leafName("kites[0].final_position_m[1]"), "final_position_m");
  EXPECT_EQ(leafName("status"), "status");
}

TEST(Compare, AbsolutePlusRelativeBound) {
  ToleranceTable table;
  table.byField["x"] = {0.1, 0.01, "test", ""};
  table.fallback = {0.0, 0.0, "exact", ""};
  Golden g;
  g.metrics = {{"x", 100.0}, {"name", "a"}, {"gone", 1.0}};
  // Allowed at golden 100: 0.1 + 0.01 · 100 = 1.1.
  auto rows = compare(g, {{"x", 101.05}, {"name", "a"}, {"extra", 2.0}}, table);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].verdict, Verdict::Pass);
  EXPECT_NEAR(rows[0].allowed, 1.1, 1e-12);
  EXPECT_EQ(rows[1].verdict, Verdict::Pass);
  EXPECT_EQ(rows[2].verdict, Verdict::Missing);
  EXPECT_EQ(rows[3].verdict, Verdict::New);
  rows = compare(g, {{"x", 101.2}, {"name", "b"}, {"gone", 1.0}}, table);
  EXPECT_EQ(rows[0].verdict, Verdict::Fail);
  EXPECT_EQ(rows[1].verdict, Verdict::Fail);  // strings compare exactly
  // A per-scenario override by field name wins over the table.
  g.overrides["x"] = {2.0, 0.0, "wide", ""};
  EXPECT_EQ(compare(g, {{"x", 101.2}}, table)[0].verdict, Verdict::Pass);
}

TEST(GoldenFiles, TheShippedTolerancesAndGoldensLoad) {
  const fs::path dir = fs::path(TAKO_SOURCE_DIR) / "tests" / "golden";
  auto t = loadTolerances(dir / "tolerances.json");
  ASSERT_TRUE(t.ok()) << t.error().describe();
  EXPECT_FALSE(t->byField.empty());
  int goldens = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    if (f.path().extension() != ".json" || f.path().filename() == "tolerances.json") continue;
    auto g = loadGolden(f.path());
    ASSERT_TRUE(g.ok()) << g.error().describe();
    // Every golden belongs to a shipped scenario or match.
    EXPECT_TRUE(fs::exists(fs::path(TAKO_SOURCE_DIR) / g->source)) << f.path();
    ++goldens;
  }
  EXPECT_GT(goldens, 0);
}

TEST(GoldenFiles, BadFilesNameTheFileAndTheField) {
  const fs::path dir = tempDir("bad");
  write(dir / "tolerances.json", R"({"ignore": {}, "metrics": {"altitude_mean_m": {"abs": -1, "rel": 0, "reason": "x"}},
                                     "default": {"abs": 0, "rel": 0, "reason": "exact"}})");
  auto t = loadTolerances(dir / "tolerances.json");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().describe().find("tolerances.json"), std::string::npos) << t.error().describe();
  EXPECT_NE(t.error().describe().find("metrics.altitude_mean_m.abs"), std::string::npos) << t.error().describe();

  write(dir / "tolerances.json", R"({"metrics": {"x": {"abs": 1, "rel": 0, "reason": ""}}, "default": {"abs": 0, "rel": 0, "reason": "e"}})");
  EXPECT_NE(loadTolerances(dir / "tolerances.json").error().describe().find("reason"), std::string::npos);

  write(dir / "s.json", "{\"scenario\": \"s\", \"source\": \"x\", \"metrics\": {\"a\": 1,}}");
  auto g = loadGolden(dir / "s.json");
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().describe().find("s.json"), std::string::npos) << g.error().describe();

  write(dir / "s.json", R"({"scenario": "s", "source": "x", "metrics": {"a": 1}, "tolerances": {"a": {"abs": 1, "rel": -0.1, "reason": "r"}}})");
  g = loadGolden(dir / "s.json");
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().describe().find("tolerances.a.rel"), std::string::npos) << g.error().describe();

  write(dir / "s.json", R"({"scenario": "other", "source": "x", "metrics": {"a": 1}})");
  EXPECT_NE(loadGolden(dir / "s.json").error().describe().find("scenario"), std::string::npos);

  write(dir / "s.json", R"({"scenario": "s", "source": "x", "metrics": {"a": [1]}, "extra": 1})");
  g = loadGolden(dir / "s.json");
  ASSERT_FALSE(g.ok());
  fs::remove_all(dir);
}

TEST(GoldenFiles, WriteThenReadGivesTheSameValues) {
  const fs::path dir = tempDir("roundtrip");
  Golden g;
  g.scenario = "s";
  g.source = "content/scenarios/s.json";
  g.metrics = {{"kites[0].altitude_mean_m", 28.747680618414081}, {"status", "ok"}, {"kites[0].grounded_at_s", nullptr}};
  g.overrides["lateral_mean_m"] = {0.5, 0.1, "chaotic", ""};
  ASSERT_TRUE(writeFileAtomically(dir / "s.json", formatGolden(g)).ok());
  auto back = loadGolden(dir / "s.json");
  ASSERT_TRUE(back.ok()) << back.error().describe();
  ASSERT_EQ(back->metrics.size(), 3u);
  ToleranceTable table;
  for (const MetricRow& r : compare(*back, g.metrics, table)) EXPECT_EQ(r.verdict, Verdict::Pass) << r.metric;
  EXPECT_DOUBLE_EQ(back->overrides.at("lateral_mean_m").relative, 0.1);
  EXPECT_FALSE(fs::exists(dir / "s.json.partial"));
  fs::remove_all(dir);
}

TEST(Plots, WritesAPng) {
  const fs::path dir = tempDir("plot");
  Plot p;
  p.title = "test";
  PlotSeries s;
  for (int i = 0; i < 100; ++i) { s.xs.push_back(i); s.ys.push_back(i * i); }
  s.label = "square";
  p.series.push_back(s);
  ASSERT_TRUE(writePlotPng(p, dir / "p.png").ok());
  std::ifstream in(dir / "p.png", std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  EXPECT_FALSE(writePlotPng(p, dir / "no-such-folder" / "p.png").ok());
  fs::remove_all(dir);
}

TEST(Traces, DecimatedToTheGoldenInterval) {
  Trace t;
  t.columns = {"t_s", "kite_index", "altitude_m"};
  for (int i = 0; i <= 20; ++i) t.rows.push_back({i * 0.1, 0, 10.0 + i});
  const std::string text = formatTrace(t, {"t_s", "altitude_m"}, 0.5, 6);
  EXPECT_EQ(text, "t_s,altitude_m\n0,10\n0.5,15\n1,20\n1.5,25\n2,30\n");
}
