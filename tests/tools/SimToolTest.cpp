// Runs the real tako-sim binary on scenario files and checks what a user sees:
// the JSON summary on stdout, the exit code, and errors that name file and field.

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

namespace {

using Output = tako::test::ProgramOutput;

Output runSim(const std::string& args, bool mergeStderr) { return tako::test::runProgram(TAKO_SIM_EXE, args, mergeStderr); }

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(SimTool, PrintsTheSummaryOfAShippedScenario) {
  const std::string scenario = std::string(TAKO_SOURCE_DIR) + "/content/scenarios/calm-field.json";
  Output out = runSim(scenario, false);
  ASSERT_EQ(out.exitCode, 0) << out.text;
  auto doc = tako::json::parseText(out.text, "stdout");
  ASSERT_TRUE(doc.ok()) << doc.error().describe() << "\n" << out.text;
  EXPECT_EQ((*doc)["scenario"], "calm-field");
  EXPECT_EQ((*doc)["status"], "ok");
  EXPECT_EQ((*doc)["steps"], 5000);
  EXPECT_DOUBLE_EQ((*doc)["sim_time_s"].get<double>(), 5.0);
  for (const char* key : {"wall_time_s", "real_time_factor", "state_hash", "kites"}) EXPECT_TRUE(doc->contains(key)) << key;
}

TEST(SimTool, SameScenarioTwiceGivesTheSameHash) {
  const std::string scenario = std::string(TAKO_SOURCE_DIR) + "/content/scenarios/calm-field.json";
  auto a = tako::json::parseText(runSim(scenario, false).text, "a");
  auto b = tako::json::parseText(runSim(scenario, false).text, "b");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((*a)["state_hash"], (*b)["state_hash"]);
}

TEST(SimTool, WritesATrace) {
  const std::string scenario = std::string(TAKO_SOURCE_DIR) + "/content/scenarios/calm-field.json";
  const auto trace = std::filesystem::temp_directory_path() / ("tako_sim_tool_trace-" + std::to_string(::getpid()) + ".csv");
  std::filesystem::remove(trace);
  Output out = runSim(scenario + " --out " + trace.string(), false);
  ASSERT_EQ(out.exitCode, 0);
  std::ifstream in(trace);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,kite_index,kite,", 0), 0u);
  EXPECT_FALSE(std::filesystem::exists(trace.string() + ".partial"));
}

TEST(SimTool, BadScenarioGetsAnErrorNamingFileAndField) {
  const auto path = writeTemp("tako_bad_scenario.json",
                              R"({"name": "bad", "duration_s": 1, "environment": "flat-field", "wind": {"speed_mps": -4}})");
  Output out = runSim(path.string(), true);
  EXPECT_EQ(out.exitCode, 2);
  EXPECT_NE(out.text.find(path.string() + ": wind.speed_mps: expected a number in [0, 60], got -4"), std::string::npos)
      << out.text;
}

TEST(SimTool, NaNInAScenarioIsRejected) {
  const auto path = writeTemp("tako_nan_scenario.json", R"({"name": "bad", "duration_s": NaN, "environment": "flat-field"})");
  Output out = runSim(path.string(), true);
  EXPECT_EQ(out.exitCode, 2);
  EXPECT_NE(out.text.find("duration_s: expected a finite number, got NaN"), std::string::npos) << out.text;
}

TEST(SimTool, MissingFileAndBadArgumentsAreRefused) {
  Output missing = runSim("/no/such/file.json", true);
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.text.find("/no/such/file.json: file not found"), std::string::npos) << missing.text;
  Output noArgs = runSim("", true);
  EXPECT_EQ(noArgs.exitCode, 2);
  EXPECT_NE(noArgs.text.find("usage"), std::string::npos);
  Output badOption = runSim("--frobnicate", true);
  EXPECT_EQ(badOption.exitCode, 2);
}

}  // namespace
