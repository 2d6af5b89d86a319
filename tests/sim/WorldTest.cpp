#include "tako/sim/Runner.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <sstream>

namespace tako::sim {
namespace {

// A world with no kites over flat ground: the clock, wind and hash alone.
WorldDef emptyScenario(std::uint64_t seed) {
  WorldDef def;
  def.scenario.name = "empty";
  def.scenario.durationS = 0.5;
  def.scenario.seed = seed;
  def.environment.wind.gust.amplitudeFraction = 0.1;  // so that the seed shows in the hash
  def.terrain = Heightfield::flat(-100, -100, 200, 200, 4.0);
  return def;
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
