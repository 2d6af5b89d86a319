#include "tako/sim/Runner.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <sstream>

namespace tako::sim {
namespace {

ScenarioDef emptyScenario(std::uint64_t seed) {
  ScenarioDef s;
  s.name = "empty";
  s.durationS = 0.5;
  s.seed = seed;
  s.environment.name = "flat-field";
  return s;
}

TEST(World, RunsToTheScenarioDurationInFixedSteps) {
  auto world = World::create(emptyScenario(1));
  ASSERT_TRUE(world.ok()) << world.error().describe();
  RunSummary summary = run(**world);
  EXPECT_EQ(summary.status, RunStatus::Ok);
  EXPECT_EQ(summary.steps, 500u);
  EXPECT_NEAR(summary.simTimeS, 0.5, 1e-12);
}

TEST(World, SameScenarioSameHashDifferentSeedDifferentHash) {
  auto a = World::create(emptyScenario(1));
  auto b = World::create(emptyScenario(1));
  auto c = World::create(emptyScenario(2));
  const auto ha = run(**a).stateHash, hb = run(**b).stateHash, hc = run(**c).stateHash;
  EXPECT_EQ(ha, hb);
  EXPECT_NE(ha, hc);
}

TEST(World, SummaryJsonHasTheRunnerFields) {
  auto world = World::create(emptyScenario(3));
  const json::OrderedJson j = run(**world).toJson();
  for (const char* key : {"scenario", "status", "sim_time_s", "wall_time_s", "real_time_factor", "steps", "state_hash", "kites"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["state_hash"].get<std::string>().size(), 16u);
}

TEST(World, TraceStartsWithItsHeader) {
  auto world = World::create(emptyScenario(3));
  std::ostringstream trace;
  RunOptions options;
  options.trace = &trace;
  options.traceIntervalS = 0.1;
  (void)run(**world, options);
  EXPECT_EQ(trace.str().rfind(traceHeader(), 0), 0u);
}

}  // namespace
}  // namespace tako::sim
