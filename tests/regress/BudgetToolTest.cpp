// tako-budget (the end of ./tako bench): the committed results in docs/bench/ against the
// committed budget, and budget files that are wrong.

#include "tako/core/Json.h"

#include <gtest/gtest.h>

#include "support/RunProgram.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using tako::json::Json;

namespace {

using Output = tako::test::ProgramOutput;

Output runBudget(const std::string& args) { return tako::test::runProgram(TAKO_BUDGET_EXE, args); }

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tako-budget-test-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string verdictOf(const Json& all, const std::string& id) {
  for (const Json& t : all["budget"])
    if (t["id"] == id) return t["verdict"].get<std::string>();
  return "absent";
}

}  // namespace

TEST(BudgetTool, ChecksCommittedResultsAndSaysWhatIsNotMeasured) {
  const fs::path dir = tempDir("committed");
  const fs::path docs = fs::path(TAKO_SOURCE_DIR) / "docs" / "bench";
  fs::copy_file(docs / "haptics.json", dir / "haptics.json");
  // A result whose numbers are known, added to the committed sim results where the real
  // melee benchmark writes it: a kenka run at 4x real time misses its 5x target.
  auto sim = tako::json::parseFile(docs / "sim.json");
  ASSERT_TRUE(sim.ok()) << sim.error().describe();
  (*sim)["benchmarks"].push_back(Json{{"name", "BM_MeleeMatchStep/iterations:5000"}, {"run_name", "BM_MeleeMatchStep/iterations:5000"},
                                      {"real_time", 250.0}, {"time_unit", "us"}, {"real_time_factor", 4.0}});
  std::ofstream(dir / "sim.json") << sim->dump(2);
  // Google Benchmark writes a bare NaN for an aggregate it cannot form (the CV of a
  // counter whose mean is 0); such a file still counts: 100 ms a frame misses 60 fps.
  std::ofstream(dir / "render.json") << R"({"benchmarks": [{"name": "BM_Frame_OneKite/min_time:2.000/real_time",
      "run_name": "BM_Frame_OneKite/min_time:2.000/real_time", "real_time": 100.0, "time_unit": "ms", "gl_errors": NaN}]})";
  Output out = runBudget("--results " + dir.string());
  ASSERT_EQ(out.exitCode, 0) << out.text;
  auto all = tako::json::parseFile(dir / "all.json");
  ASSERT_TRUE(all.ok()) << all.error().describe();
  // docs/bench/sim.json: 30.4x real time (median) against >= 30x; haptics p99 0.036 us.
  EXPECT_EQ(verdictOf(*all, "flight-rtf"), "met") << out.text;
  EXPECT_EQ(verdictOf(*all, "haptic-servo-p99"), "met") << out.text;
  EXPECT_EQ(verdictOf(*all, "kenka-rtf"), "NOT MET") << out.text;
  EXPECT_EQ(verdictOf(*all, "render-fps"), "NOT MET") << out.text;
  EXPECT_EQ(verdictOf(*all, "wind-16"), "not measured") << out.text;
  for (const char* key : {"cpu", "cores", "kernel", "compiler", "build_type"}) EXPECT_TRUE((*all)["machine"].contains(key)) << key;
  EXPECT_TRUE((*all)["results"].contains("sim"));
  EXPECT_EQ(runBudget("--results " + dir.string() + " --strict").exitCode, 1);
  fs::remove_all(dir);
}

TEST(BudgetTool, BadBudgetNamesTheFileAndTheField) {
  const fs::path dir = tempDir("bad");
  std::ofstream(dir / "budget.json") << R"({"targets": [{"id": "a", "issue": 1, "what": "x", "bench": "sim",
      "benchmark": "BM", "field": "real_time", "unit": "us", "max": 1, "min": 0}]})";
  Output out = runBudget("--budget " + (dir / "budget.json").string() + " --results " + dir.string());
  EXPECT_EQ(out.exitCode, 2);
  EXPECT_NE(out.text.find("budget.json: targets[0].max"), std::string::npos) << out.text;
  std::ofstream(dir / "budget.json") << R"({"targets": [{"id": "a", "issue": 1, "what": "x", "benchmark": "(",
      "field": "real_time", "unit": "us", "max": 1}]})";
  out = runBudget("--budget " + (dir / "budget.json").string() + " --results " + dir.string());
  EXPECT_EQ(out.exitCode, 2);
  EXPECT_NE(out.text.find("targets[0].benchmark"), std::string::npos) << out.text;
  fs::remove_all(dir);
}
