// A fast slice of the stress matrix (tools/stress): the same cases, checks and bounds
// as `./tako stress`, on few enough seeds to run with every `./tako test`.

#include "StressCase.h"

#include "tako/sim/Scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace tako::stress {
namespace {

Catalog catalog() {
  auto c = listCatalog();
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().describe());
  return c.ok() ? *c : Catalog{};
}

// The generator draws inside the issue's ranges and reaches their ends: wind 0–25 m/s,
// line 5–300 m, dt 0.5–4 ms, yanks up to 20 m/s; every kite and environment within K·E seeds.
TEST(StressCases, CoverTheRangesAndEveryKiteAndEnvironment) {
  const Catalog cat = catalog();
  ASSERT_FALSE(cat.kites.empty());
  std::set<std::pair<std::string, std::string>> pairs;
  double windLo = 1e9, windHi = -1e9, lineLo = 1e9, lineHi = -1e9, dtLo = 1e9, dtHi = -1e9, yankHi = 0.0;
  int reels = 0;
  const std::uint64_t n = 2000;
  for (std::uint64_t seed = 0; seed < n; ++seed) {
    const StressCase c = makeCase(seed, cat);
    if (seed < cat.kites.size() * cat.environments.size()) pairs.insert({c.kite, c.environment});
    windLo = std::min(windLo, c.windSpeedMps);
    windHi = std::max(windHi, c.windSpeedMps);
    lineLo = std::min(lineLo, c.lineLengthM);
    lineHi = std::max(lineHi, c.lineLengthM);
    dtLo = std::min(dtLo, c.dtS);
    dtHi = std::max(dtHi, c.dtS);
    double handLowestY = 1.5;
    for (const Yank& y : c.yanks) {
      yankHi = std::max(yankHi, std::hypot(y.velocity[0], y.velocity[1], y.velocity[2]));
      handLowestY += std::min(0.0, y.velocity[1] * y.durationS);
    }
    // The hand never goes below 0.3 m, whatever order the yanks come in.
    EXPECT_GE(handLowestY, 0.3 - 1e-9) << seed;
    if (c.reelRateMps > 0.0) ++reels;
    // The same seed gives the same case.
    const StressCase again = makeCase(seed, cat);
    EXPECT_EQ(toScenarioJson(c).dump(), toScenarioJson(again).dump());
  }
  EXPECT_EQ(pairs.size(), cat.kites.size() * cat.environments.size());
  EXPECT_DOUBLE_EQ(windLo, 0.0);
  EXPECT_DOUBLE_EQ(windHi, 25.0);
  EXPECT_NEAR(lineLo, 5.0, 1e-9);
  EXPECT_NEAR(lineHi, 300.0, 1e-9);
  EXPECT_DOUBLE_EQ(dtLo, 0.0005);
  EXPECT_DOUBLE_EQ(dtHi, 0.004);
  EXPECT_NEAR(yankHi, 20.0, 1e-9);
  // Half the cases reel (the default probability); 2000 draws put it within ±5 % at 4.5 σ.
  EXPECT_NEAR(reels / static_cast<double>(n), 0.5, 0.05);
}

// A case is an ordinary scenario: its file parses with the scenario reader.
TEST(StressCases, AreValidScenarioFiles) {
  const Catalog cat = catalog();
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const StressCase c = makeCase(seed, cat);
    auto parsed = sim::parseScenario(json::Json::parse(toScenarioJson(c).dump()), "<case>");
    ASSERT_TRUE(parsed.ok()) << describe(c) << ": " << parsed.error().describe();
    EXPECT_EQ(parsed->seed, seed);
    EXPECT_EQ(parsed->kites.size(), 1u);
  }
}

// Every case's world can be built: the launch is lifted clear of the ground where a
// short line points at the hill's slope. Seed 6513 (a diamond on a 12.6 m line toward
// the hill, drawn at 22° elevation, now 32°) was refused by sim::World, "the kite would start
// inside the ground", before the generator checked the launch. The other seeds are the
// first hill cases, every fourth pair.
TEST(StressCases, EveryLaunchStartsClearOfTheGround) {
  const Catalog cat = catalog();
  ASSERT_EQ(cat.grounds.size(), cat.environments.size());
  std::vector<std::uint64_t> seeds{6513};
  const std::uint64_t pairs = cat.kites.size() * cat.environments.size();
  for (std::uint64_t seed = 0; seed < 6 * pairs; seed += 4) seeds.push_back(seed);
  for (std::uint64_t seed : seeds) {
    StressCase c = makeCase(seed, cat);
    EXPECT_GE(c.launchElevationDeg, 20.0);
    EXPECT_LE(c.launchElevationDeg, 85.0);
    // Built and flown for a moment: the world accepts the launch.
    c.durationS = 0.05;
    c.yanks.clear();
    c.reelRateMps = 0.0;
    const CaseResult r = runCase(c);
    EXPECT_TRUE(r.built) << describe(c) << ": " << r.status;
  }
  const StressCase found = makeCase(6513, cat);
  EXPECT_EQ(found.environment, "hill");
  EXPECT_GT(found.launchElevationDeg, 25.0) << "the drawn elevation was not raised";
}

// A case that cannot be built is a failure with a reason, not a pass.
TEST(StressCases, AnUnknownKiteFailsWithItsReason) {
  StressCase c = makeCase(0, catalog());
  c.kite = "no-such-kite";
  const CaseResult r = runCase(c);
  EXPECT_FALSE(r.passed());
  ASSERT_FALSE(r.failures.empty());
  EXPECT_NE(r.failures.front().find("no-such-kite"), std::string::npos) << r.failures.front();
}

// Nine seeds: every kite over every environment once, with shortened holds; the
// checks and bounds are those of runCase (finite, 1 % strain, airspeed, tension, reel limits).
TEST(StressSlice, NineSeedsFlyEveryKiteOverEveryEnvironment) {
  const Catalog cat = catalog();
  CaseOptions options;
  options.holdDurationS = 5.0;
  options.reelProbability = 0.35;
  const std::uint64_t count = cat.kites.size() * cat.environments.size();
  for (std::uint64_t seed = 0; seed < count; ++seed) {
    const StressCase c = makeCase(seed, cat, options);
    const CaseResult r = runCase(c);
    std::string why;
    for (const auto& f : r.failures) why += "\n  " + f;
    EXPECT_TRUE(r.passed()) << describe(c) << why << "\n  replay: " << replayCommand(c)
                            << " --duration 5 --reel-probability 0.35";
    EXPECT_GT(r.simTimeS, 0.999 * c.durationS) << describe(c);
    EXPECT_LE(r.maxStrain, kStrainLimit) << describe(c);
  }
}

// The cases the stress matrix found diverging (docs/robustness.md), the first three while reeling in,
// flown from their committed scenario files whatever the generator becomes, through every
// check of runCase (finite, 1 % strain, hand speed, reel limits, airspeed and tension bounds):
//  106: reeling a slack 125 m line in at 8.4 m/s, 0.5 ms steps, no wind; the line coiled
//       at the hand and the segment merge threw node 1 out at 1000 m/s (the merged rest
//       length now starts at the nodes' distance);
// 1045: the line reeled to two segments in a 25 m/s gale at 4 ms steps; the ends' anchor
//       gaps grew to metres and the kite ran away (the end nodes are now held within half a
//       segment of hand and bridle);
// 1149: a yank drove the hand 3 m into the hill and node 1 ran away (a hand target inside
//       the ground is now lifted to its clearance);
// and one found by the second matrix (seeds 3000–3319), without reeling:
// 3286: a 105 m line blown past the edge of the 128 m coast sank below the ground there,
//       and a node coming back over the edge was lifted 1.4 m in one step (the ground now
//       continues at the edge's height for the ropes);
// and one found by the third matrix (seeds 4000–4319):
// 4105: a kite on a 101 m line in a 25 m/s gale over the coast was blown past the grid's
//       edge and fell through the world (Bullet's heightfield ends there); its line's end,
//       held on the ground and pulled after the sinking kite, ran away at 5.2 s (a floor
//       under the lowest ground now continues the kite's ground).
class FoundCase : public ::testing::TestWithParam<int> {};

TEST_P(FoundCase, FliesThroughEveryCheck) {
  const std::string path = std::string(TAKO_SOURCE_DIR) + "/tests/robust/cases/stress-" +
                           std::to_string(GetParam()) + ".json";
  auto text = json::parseFile(path);
  ASSERT_TRUE(text.ok()) << text.error().describe();
  auto c = caseFromScenarioJson(*text, path);
  ASSERT_TRUE(c.ok()) << c.error().describe();
  ASSERT_EQ(c->seed, static_cast<std::uint64_t>(GetParam()));
  // The file is the case: written again, it is the same scenario.
  EXPECT_EQ(json::Json::parse(toScenarioJson(*c).dump()), *text);
  const CaseResult r = runCase(*c);
  std::string why;
  for (const auto& f : r.failures) why += "\n  " + f;
  EXPECT_TRUE(r.passed()) << describe(*c) << why;
  EXPECT_EQ(r.status, "ok");
  EXPECT_GT(r.simTimeS, 0.999 * c->durationS);
  EXPECT_LE(r.maxStrain, kStrainLimit);
}

INSTANTIATE_TEST_SUITE_P(StressSlice, FoundCase, ::testing::Values(106, 1045, 1149, 3286, 4105));

// A case file that is not one says why.
TEST(StressCases, AScenarioThatIsNotACaseFailsWithItsReason) {
  auto c = caseFromScenarioJson(json::Json::parse(R"({"seed": 1, "dt_s": 0.001})"), "<not a case>");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().describe().find("<not a case>"), std::string::npos) << c.error().describe();
}

}  // namespace
}  // namespace tako::stress
