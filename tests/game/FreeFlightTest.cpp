// Free flight: the scenario the game builds, and its fallbacks for bad names.
#include "FreeFlight.h"
#include "SimRunner.h"

#include <gtest/gtest.h>

namespace tako::game {
namespace {

TEST(FreeFlight, FlyersStandFifteenMetresApart) {
  GameOptions o;
  o.kites = {"rectangle", "diamond", "yakko"};
  const sim::ScenarioDef s = freeFlightScenario(o);
  ASSERT_EQ(s.kites.size(), 3u);
  EXPECT_DOUBLE_EQ((s.kites[2].handM - s.kites[0].handM).norm(), 30.0);
  EXPECT_EQ(s.kites[1].kite.name, "diamond");
}

TEST(FreeFlight, UnknownNamesFallBackWithAWarning) {
  GameOptions o;
  o.kites = {"no-such-kite"};
  o.environment = "the-moon";
  auto w = buildWorld(o);
  ASSERT_TRUE(w.ok()) << w.error().describe();
  ASSERT_EQ(w->warnings.size(), 2u);
  EXPECT_NE(w->warnings[0].find("no-such-kite"), std::string::npos);
  EXPECT_NE(w->warnings[1].find("the-moon"), std::string::npos);
  EXPECT_EQ(w->def.kiteNames[0], "rectangle");
  EXPECT_EQ(w->def.scenario.environment.name, "flat-field");
}

TEST(FreeFlight, WindOverrideReachesTheWorld) {
  GameOptions o;
  o.windSpeedMps = 9.0;
  auto w = buildWorld(o);
  ASSERT_TRUE(w.ok()) << w.error().describe();
  EXPECT_DOUBLE_EQ(w->def.environment.wind.speedMps, 9.0);
}

TEST(SimRunner, LockstepStepsPublishAndReset) {
  auto w = buildWorld(GameOptions{});
  ASSERT_TRUE(w.ok());
  auto world = sim::World::create(w->def);
  ASSERT_TRUE(world.ok());
  haptics::HandExchange exchange;
  SimRunner runner(std::move(*world), &exchange);
  runner.advance(100);
  sim::WorldSnapshot s;
  EXPECT_TRUE(runner.latest(s));
  EXPECT_EQ(s.steps, 100u);
  EXPECT_NEAR(s.timeS, 0.1, 1e-9);
  // The tension went back to the servo side each step.
  haptics::HandFeedback feedback;
  EXPECT_TRUE(exchange.latestFeedback(feedback));
  EXPECT_EQ(feedback.sequence, 100u);
  // A hand command from the servo side moves the first kite's hand.
  haptics::HandCommand command;
  command.targetWorldM = Vec3(-1.0, 1.5, 0.0);
  command.sequence = 1;
  exchange.publishCommand(command);
  runner.advance(2000);
  runner.latest(s);
  EXPECT_NEAR(s.kites[0].sample.handPositionM.x(), s.flyerPositionM.x() - 1.0, 0.01);
  // Reset: a fresh world starts at step 0.
  auto fresh = sim::World::create(w->def);
  ASSERT_TRUE(fresh.ok());
  runner.replaceWorld(std::move(*fresh));
  runner.latest(s);
  EXPECT_EQ(s.steps, 0u);
}

}  // namespace
}  // namespace tako::game
