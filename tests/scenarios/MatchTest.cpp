// Kenka-dako matches from content/matches/, run through the same path as `./tako sim`
// (assets loads the match, sim::Match plays it).

#include "tako/assets/MatchLoader.h"
#include "tako/sim/Match.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace tako::sim {
namespace {

assets::LoadedMatch loadMatch(const std::string& name) {
  auto loaded = assets::loadMatchFile(std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "matches" / (name + ".json"));
  EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.error().describe());
  return loaded.ok() ? std::move(*loaded) : assets::LoadedMatch{};
}

std::unique_ptr<Match> build(const assets::LoadedMatch& loaded) {
  auto match = Match::create(loaded.match, loaded.world);
  EXPECT_TRUE(match.ok()) << (match.ok() ? "" : match.error().describe());
  return match.ok() ? std::move(*match) : nullptr;
}

TEST(Match, ShippedMatchesLoad) {
  for (const char* name : {"duel", "melee"}) {
    const assets::LoadedMatch m = loadMatch(name);
    EXPECT_GE(m.match.kites.size(), 2u) << name;
    EXPECT_LE(m.match.kites.size(), 6u) << name;
    EXPECT_EQ(m.match.kites.size(), m.world.kites.size()) << name;
  }
  EXPECT_EQ(loadMatch("melee").match.kites.size(), 6u);
}

TEST(Match, ACutStringPutsTheKiteOutAndTheOtherWins) {
  const assets::LoadedMatch loaded = loadMatch("duel");
  auto match = build(loaded);
  ASSERT_TRUE(match);
  // 4 s of flight: the pilots are still settling, nobody is out.
  while (match->world().timeS() < 4.0) ASSERT_EQ(match->step(), RunStatus::Ok);
  ASSERT_FALSE(match->finished());
  const double pullBeforeN = match->world().kiteSample(1).tensionAtHandN;
  const double downwindBeforeM = match->world().kiteSample(1).kitePositionM.dot(match->world().meanWindDirection());
  // Blue's line parts halfway (as a saw would part it): blue is out, red wins.
  ASSERT_TRUE(match->world().cutString(1, 0.5).ok());
  ASSERT_EQ(match->step(), RunStatus::Ok);
  ASSERT_TRUE(match->finished());
  EXPECT_EQ(match->winner(), 0);
  EXPECT_EQ(match->kiteStatus(1).state, MatchKiteStatus::State::Cut);
  ASSERT_GE(match->events().size(), 2u);
  EXPECT_EQ(match->events()[0].type, MatchEvent::Type::Cut);
  EXPECT_EQ(match->events()[0].kite, 1);
  EXPECT_EQ(match->events().back().type, MatchEvent::Type::Winner);
  EXPECT_EQ(match->events().back().kite, 0);
  // The freed kite sails off downwind with the rest of its line, and the flyer holds a
  // limp end: 6 s later the kite is ≥ 5 m further downwind (it drifts at a good part of
  // the 6 m/s wind while it falls) and the pull on the hand is under a tenth of what it
  // was (15 m of 1 g/m line weigh 0.15 N against a kite's pull of ~25 N).
  World& world = match->world();
  while (world.timeS() < 10.0) ASSERT_EQ(world.step(), RunStatus::Ok);
  EXPECT_EQ(world.kiteSample(1).state, KiteState::Cut);
  EXPECT_GT(world.kiteSample(1).kitePositionM.dot(world.meanWindDirection()), downwindBeforeM + 5.0);
  EXPECT_LT(world.kiteSample(1).tensionAtHandN, 0.1 * pullBeforeN);
  WorldSnapshot snap;
  world.snapshot(snap);
  EXPECT_TRUE(snap.kites[1].cut);
  EXPECT_FALSE(snap.kites[1].freeString.nodesWorldM.empty());
  EXPECT_TRUE(snap.kites[0].freeString.nodesWorldM.empty());
}

// Plays a whole match; returns its summary.
MatchSummary play(const assets::LoadedMatch& loaded, std::uint64_t seed) {
  assets::LoadedMatch copy = loaded;
  copy.match.scenario.seed = seed;
  copy.world.scenario.seed = seed;
  auto match = build(copy);
  if (!match) return {};
  return runMatch(*match);
}

TEST(Match, SameSeedSameEventsAndStateBitForBit) {
  const assets::LoadedMatch loaded = loadMatch("duel");
  const MatchSummary a = play(loaded, 2), b = play(loaded, 2);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].type, b.events[i].type);
    EXPECT_EQ(a.events[i].kite, b.events[i].kite);
    EXPECT_EQ(a.events[i].timeS, b.events[i].timeS);  // exact: the same steps
  }
  EXPECT_EQ(a.winner, b.winner);
  EXPECT_EQ(a.run.stateHash, b.run.stateHash);
  EXPECT_EQ(a.run.steps, b.run.steps);
}

TEST(Match, AiDuelsEndWithAWinnerWithinTheTimeLimitForMostSeeds) {
  // content/matches/duel.json (red: bidoro, difficulty 0.7; blue: cotton, 0.5; 120 s)
  // for seeds 1–20. Measured when written: 20 of 20 decided, 17 by red cutting blue's
  // line, 3 by red's kite touching the ground (docs/kenka.md). The bounds, 15 decided and
  // 10 cuts of 20, leave room for a retuned pilot or wind model without letting "most" slip.
  const assets::LoadedMatch loaded = loadMatch("duel");
  int decided = 0, byCut = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const MatchSummary s = play(loaded, seed);
    ASSERT_EQ(s.run.status, RunStatus::Ok) << "seed " << seed << ": " << s.run.message;
    if (s.winner >= 0) ++decided;
    for (const MatchEvent& e : s.events) byCut += e.type == MatchEvent::Type::Cut ? 1 : 0;
  }
  RecordProperty("decided", decided);
  RecordProperty("by_cut", byCut);
  EXPECT_GE(decided, 15);
  EXPECT_GE(byCut, 10);
}

}  // namespace
}  // namespace tako::sim
