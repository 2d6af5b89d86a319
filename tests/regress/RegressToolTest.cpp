// Runs the real tako-regress on shipped scenarios against the committed goldens and
// checks what a user sees: a perturbed physics is a regression naming the metric that
// moved, an unperturbed run passes, a run whose second copy differs is reported as
// non-deterministic, and bad goldens get messages naming the file and the field.

#include "tako/core/Json.h"
#include "tako/regress/Support.h"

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

Output run(const std::string& args) { return tako::test::runProgram(TAKO_REGRESS_EXE, args); }

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tako-regress-tool-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

Json readJson(const fs::path& p) {
  auto doc = tako::json::parseFile(p);
  return doc.ok() ? *doc : Json();
}

// The verdict of `metric` of `scenario` in a --json result.
std::string verdictOf(const Json& results, const std::string& scenario, const std::string& metric) {
  for (const Json& s : results["scenarios"])
    if (s["scenario"] == scenario)
      for (const Json& m : s["metrics"])
        if (m["metric"] == metric) return m["verdict"].get<std::string>();
  return "absent";
}

const fs::path kGolden = fs::path(TAKO_SOURCE_DIR) / "tests" / "golden";

}  // namespace

TEST(RegressTool, UnperturbedScenarioPasses) {
  const fs::path dir = tempDir("pass");
  Output out = run("--filter no-wind -j 2 --json " + (dir / "r.json").string());
  ASSERT_EQ(out.exitCode, 0) << out.text;
  Json r = readJson(dir / "r.json");
  ASSERT_EQ(r["scenarios"].size(), 1u);
  EXPECT_TRUE(r["scenarios"][0]["passed"].get<bool>());
  EXPECT_TRUE(r["scenarios"][0]["deterministic"].get<bool>());
  EXPECT_NE(out.text.find("1 passed, 0 failed"), std::string::npos) << out.text;
  fs::remove_all(dir);
}

TEST(RegressTool, HeavierKiteIsARegressionInElevationAndAltitude) {
  // pull-to-climb ends in steady flight. A kite 30 % heavier (sail, spars, tails:
  // 0.3 × 0.2 kg/m² × 0.96 m² ≈ 0.06 kg more) needs more of its lift to carry its own
  // weight, so the line's pull turns toward the horizontal and the kite settles lower on
  // the same line: its elevation and altitude drop (measured: −0.77° and −0.18 m, against
  // tolerances of 0.05° and ~0.05 m set from the rounding spread, tests/golden/tolerances.json).
  // What must not fail are the fields a mass cannot change: the step count and the line
  // paid out.
  const fs::path dir = tempDir("mass");
  Output out = run("--filter pull-to-climb -j 2 --test-mass-scale 1.3 --json " + (dir / "r.json").string() +
                   " --report " + (dir / "report").string());
  EXPECT_EQ(out.exitCode, 1) << out.text;
  Json r = readJson(dir / "r.json");
  EXPECT_EQ(verdictOf(r, "pull-to-climb", "kites[0].elevation_mean_deg"), "REGRESSION") << out.text;
  EXPECT_EQ(verdictOf(r, "pull-to-climb", "kites[0].altitude_mean_m"), "REGRESSION") << out.text;
  EXPECT_EQ(verdictOf(r, "pull-to-climb", "steps"), "ok");
  EXPECT_EQ(verdictOf(r, "pull-to-climb", "kites[0].line_out_m"), "ok");
  // It is still deterministic: both runs carry the same perturbation.
  EXPECT_TRUE(r["scenarios"][0]["deterministic"].get<bool>());
  // The table names the metric, and the report has the plots.
  EXPECT_NE(out.text.find("pull-to-climb: kites[0].elevation_mean_deg REGRESSION"), std::string::npos) << out.text;
  EXPECT_TRUE(fs::exists(dir / "report" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "report" / "plots" / "pull-to-climb-tension.png"));
  fs::remove_all(dir);
}

TEST(RegressTool, TwoDifferentHashesAreReportedAsNonDeterministic) {
  // The second run's kite masses differ by one part in 1e9: every metric stays inside
  // its tolerance, but the state hash (bit-exact) must differ, and that alone fails the
  // run. (Not no-wind: with no air a falling kite's motion does not depend on its mass.)
  const fs::path dir = tempDir("nondet");
  Output out = run("--filter pull-to-climb -j 2 --test-perturb-second-run --json " + (dir / "r.json").string());
  EXPECT_EQ(out.exitCode, 1) << out.text;
  Json r = readJson(dir / "r.json");
  ASSERT_EQ(r["scenarios"].size(), 1u);
  EXPECT_FALSE(r["scenarios"][0]["deterministic"].get<bool>());
  EXPECT_NE(r["scenarios"][0]["hashes"][0], r["scenarios"][0]["hashes"][1]);
  EXPECT_NE(out.text.find("NON-DETERMINISTIC"), std::string::npos) << out.text;
  fs::remove_all(dir);
}

TEST(RegressTool, MissingGoldenFailsAndSaysHowToWriteIt) {
  const fs::path dir = tempDir("missing");
  fs::copy_file(kGolden / "tolerances.json", dir / "tolerances.json");
  Output out = run("--filter calm-field --golden " + dir.string());
  EXPECT_EQ(out.exitCode, 1) << out.text;
  EXPECT_NE(out.text.find("no golden: " + (dir / "calm-field.json").string()), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("--update-golden --filter calm-field"), std::string::npos) << out.text;

  // Writing it: the golden and its trace appear, say what they hold, and then pass.
  out = run("--filter calm-field --golden " + dir.string() + " --update-golden");
  ASSERT_EQ(out.exitCode, 0) << out.text;
  EXPECT_NE(out.text.find("calm-field: new golden"), std::string::npos) << out.text;
  EXPECT_TRUE(fs::exists(dir / "calm-field.json"));
  EXPECT_TRUE(fs::exists(dir / "calm-field.trace.csv"));
  EXPECT_EQ(run("--filter calm-field --golden " + dir.string()).exitCode, 0);

  // A changed golden value is reported on update as old -> new.
  {
    auto read = tako::regress::readFile(dir / "calm-field.json");
    ASSERT_TRUE(read.ok());
    std::string text = *read;
    const auto at = text.find("\"steps\": 5000");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 13, "\"steps\": 4999");
    std::ofstream(dir / "calm-field.json") << text;
  }
  out = run("--filter calm-field --golden " + dir.string());
  EXPECT_EQ(out.exitCode, 1);
  EXPECT_NE(out.text.find("calm-field: steps REGRESSION"), std::string::npos) << out.text;
  out = run("--filter calm-field --golden " + dir.string() + " --update-golden");
  EXPECT_NE(out.text.find("calm-field: steps 4999 -> 5000"), std::string::npos) << out.text;
  fs::remove_all(dir);
}

TEST(RegressTool, BadGoldensAreNamedBeforeAnythingRuns) {
  const fs::path dir = tempDir("bad");
  fs::copy_file(kGolden / "tolerances.json", dir / "tolerances.json");
  // Malformed JSON: the file and the line.
  std::ofstream(dir / "calm-field.json") << "{\"scenario\": \"calm-field\",, }";
  Output out = run("--filter calm-field --golden " + dir.string());
  EXPECT_EQ(out.exitCode, 2) << out.text;
  EXPECT_NE(out.text.find((dir / "calm-field.json").string()), std::string::npos) << out.text;
  // A negative tolerance: the file and the field.
  std::ofstream(dir / "calm-field.json")
      << R"({"scenario": "calm-field", "source": "content/scenarios/calm-field.json", "metrics": {"steps": 5000},
             "tolerances": {"steps": {"abs": -1, "rel": 0, "reason": "x"}}})";
  out = run("--filter calm-field --golden " + dir.string());
  EXPECT_EQ(out.exitCode, 2) << out.text;
  EXPECT_NE(out.text.find("calm-field.json: tolerances.steps.abs"), std::string::npos) << out.text;
  fs::remove(dir / "calm-field.json");
  // A golden for a scenario that no longer exists.
  std::ofstream(dir / "retired-scenario.json") << R"({"scenario": "retired-scenario", "source": "x", "metrics": {"a": 1}})";
  out = run("--golden " + dir.string());
  EXPECT_EQ(out.exitCode, 2) << out.text;
  EXPECT_NE(out.text.find("retired-scenario.json: golden for a scenario that no longer exists"), std::string::npos) << out.text;
  fs::remove(dir / "retired-scenario.json");
  // A broken tolerance table stops everything.
  std::ofstream(dir / "tolerances.json") << R"({"metrics": {}, "default": {"abs": 0, "rel": -1, "reason": "x"}})";
  out = run("--filter calm-field --golden " + dir.string());
  EXPECT_EQ(out.exitCode, 2) << out.text;
  EXPECT_NE(out.text.find("tolerances.json: default.rel"), std::string::npos) << out.text;
  fs::remove_all(dir);
}

TEST(RegressTool, UpdateGoldenIsAllOrNothingAndNeedsNames) {
  Output out = run("--update-golden");
  EXPECT_EQ(out.exitCode, 2);
  EXPECT_NE(out.text.find("--filter"), std::string::npos) << out.text;

  // A root with one good scenario and one that cannot be built: neither golden is written.
  const fs::path root = tempDir("root"), golden = tempDir("golden");
  fs::create_directories(root / "content" / "scenarios");
  fs::copy_file(fs::path(TAKO_SOURCE_DIR) / "content" / "scenarios" / "calm-field.json", root / "content" / "scenarios" / "good.json");
  std::ofstream(root / "content" / "scenarios" / "broken.json")
      << R"({"name": "broken", "duration_s": 1, "environment": "flat-field", "kites": [{"kite": "no-such-kite"}]})";
  fs::copy_file(kGolden / "tolerances.json", golden / "tolerances.json");
  out = run("--root " + root.string() + " --golden " + golden.string() + " --filter '*' --update-golden");
  EXPECT_EQ(out.exitCode, 1) << out.text;
  EXPECT_NE(out.text.find("no-such-kite"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("no golden written"), std::string::npos) << out.text;
  EXPECT_FALSE(fs::exists(golden / "good.json"));
  EXPECT_FALSE(fs::exists(golden / "broken.json"));
  fs::remove_all(root);
  fs::remove_all(golden);
}

TEST(RegressTool, BadArguments) {
  EXPECT_EQ(run("-j 0").exitCode, 2);
  EXPECT_EQ(run("--frobnicate").exitCode, 2);
  Output out = run("--filter no-such-scenario");
  EXPECT_EQ(out.exitCode, 2);
  EXPECT_NE(out.text.find("no scenario matches"), std::string::npos) << out.text;
}
