// Kenka-dako in the game: the runner steps a Match exactly as sim::runMatch does (same
// events, same state hash), a person's device reaches their kite through the same
// runner path, a cut shows on the HUD and the results and the kite sails off downwind,
// the match view keeps every kite in frame, headless matches render without GL errors,
// and more people than devices hands the extra kites to AI pilots with a message.
#include "Game.h"
#include "MatchMode.h"
#include "SimRunner.h"

#include "tako/assets/MatchLoader.h"

#include <SDL2/SDL.h>
#include "support/VirtualController.h"
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace tako::game {
namespace {

const bool kOffscreen = [] { return ::setenv("SDL_VIDEODRIVER", "offscreen", 1) == 0; }();

std::filesystem::path matchFile(const char* name) { return std::filesystem::path(TAKO_SOURCE_DIR) / "content/matches" / name; }

assets::LoadedMatch load(const char* name) {
  auto m = assets::loadMatchFile(matchFile(name));
  EXPECT_TRUE(m.ok()) << m.error().describe();
  return m.ok() ? *m : assets::LoadedMatch{};
}

std::unique_ptr<sim::Match> create(const assets::LoadedMatch& m) {
  auto match = sim::Match::create(m.match, m.world);
  EXPECT_TRUE(match.ok()) << match.error().describe();
  return match.ok() ? std::move(*match) : nullptr;
}

GameOptions smallMatch(const char* name) {
  GameOptions o;
  o.widthPx = 320;
  o.heightPx = 180;
  o.screenshot = "unused.png";  // capture mode: hidden window, lockstep
  o.warmupS = 0.0;
  o.match = matchFile(name).string();
  return o;
}

// The runner in lockstep (no thread) steps the Match on the caller's thread with the
// same code the thread runs; with no people in the duel it must reproduce runMatch bit
// for bit: the same events at the same times, the same winner, the same state hash at
// the step that decided it.
TEST(MatchMode, RunnerSteppingTheDuelGivesRunMatchsEventsAndHash) {
  const assets::LoadedMatch duel = load("duel.json");
  auto direct = create(duel);
  ASSERT_NE(direct, nullptr);
  const sim::MatchSummary expected = sim::runMatch(*direct);
  ASSERT_GE(expected.winner, 0) << "the duel is decided (docs/kenka.md)";

  SimRunner runner(Simulation(create(duel)), {});
  MatchState state;
  const auto limitSteps = static_cast<int>(std::lround(duel.match.scenario.durationS / duel.match.scenario.dtS));
  bool crossedOnHud = false;  // the lines touch long before one parts
  for (int done = 0; done <= limitSteps && !state.finished; done += 100) {
    runner.advance(100);
    runner.latestMatch(state);
    if (!state.finished)
      for (const auto& card : makeMatchHud(state, duel.match, {}).players) crossedOnHud |= card.inContact;
  }
  EXPECT_TRUE(crossedOnHud);
  ASSERT_TRUE(state.active);
  ASSERT_TRUE(state.finished);
  EXPECT_EQ(state.winner, expected.winner);
  ASSERT_EQ(state.events.size(), expected.events.size());
  for (std::size_t i = 0; i < state.events.size(); ++i) {
    EXPECT_EQ(state.events[i].timeS, expected.events[i].timeS) << i;
    EXPECT_EQ(state.events[i].type, expected.events[i].type) << i;
    EXPECT_EQ(state.events[i].kite, expected.events[i].kite) << i;
    EXPECT_EQ(state.events[i].by, expected.events[i].by) << i;
  }
  EXPECT_EQ(state.finishStateHash, expected.run.stateHash);
  EXPECT_EQ(state.finishTimeS, expected.run.simTimeS);
  for (std::size_t i = 0; i < state.kites.size(); ++i) {
    EXPECT_EQ(state.kites[i].score, expected.kites[i].score) << i;
    EXPECT_EQ(state.kites[i].state, expected.kites[i].state) << i;
  }
}

// A person's hand arrives through a HandExchange (as from their servo loop) and moves
// their kite exactly as Match::setPlayerInput does when the match is stepped directly.
TEST(MatchMode, PlayerInputThroughTheRunnerMatchesDirectInput) {
  assets::LoadedMatch duel = load("duel.json");
  duel.match.kites[1].pilot.kind = sim::PilotDef::Kind::Player;
  auto direct = create(duel);
  ASSERT_NE(direct, nullptr);
  haptics::HandExchange exchange;
  SimRunner runner(Simulation(create(duel)), {HandLink{1, &exchange}});
  const Vec3 start = duel.match.scenario.kites[1].handM;
  for (int step = 1; step <= 1500; ++step) {
    // A made-up hand: a slow sway and a pull, with the line paid out a little.
    const double t = 0.001 * step;
    haptics::HandCommand c;
    c.targetWorldM = start + Vec3(-0.3 * std::sin(2.0 * t), 0.2 * std::sin(3.0 * t), 0.4 * std::sin(t));
    c.reelRateMps = t < 1.0 ? 0.5 : 0.0;
    c.sequence = static_cast<std::uint64_t>(step);
    exchange.publishCommand(c);
    runner.advance(1);
    direct->setPlayerInput(1, c.targetWorldM, c.reelRateMps);
    direct->step();
  }
  sim::WorldSnapshot a, b;
  runner.latest(a);
  direct->world().snapshot(b);
  ASSERT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.kites.size(), b.kites.size());
  for (std::size_t i = 0; i < a.kites.size(); ++i) {
    EXPECT_EQ(a.kites[i].positionWorldM, b.kites[i].positionWorldM) << i;
    EXPECT_EQ(a.kites[i].sample.handPositionM, b.kites[i].sample.handPositionM) << i;
    EXPECT_EQ(a.kites[i].string.nodesWorldM, b.kites[i].string.nodesWorldM) << i;
  }
  // The hand really moved with the input (not held at the scripted start).
  EXPECT_GT((a.kites[1].sample.handPositionM - (a.flyerPositionM + start)).norm(), 0.01);
  // And the tension went back to the device.
  haptics::HandFeedback feedback;
  ASSERT_TRUE(exchange.latestFeedback(feedback));
  EXPECT_EQ(feedback.sequence, 1500u);
  EXPECT_EQ(feedback.tensionN, std::max(0.0, b.kites[1].sample.tensionAtHandN));
}

// Drive the duel to a cut (the string sawn through at its middle by hand, as a test may:
// World::cutString), then let the runner take over: the HUD and the results say so, and
// the kite, free of its flyer, sails off downwind with its piece of line.
TEST(MatchMode, ACutShowsOnTheHudAndResultsAndTheKiteSailsDownwind) {
  const assets::LoadedMatch duel = load("duel.json");
  auto match = create(duel);
  ASSERT_NE(match, nullptr);
  for (int i = 0; i < 10000; ++i) match->step();  // 10 s: both kites up, past the launch grace
  ASSERT_FALSE(match->finished());
  ASSERT_TRUE(match->world().cutString(1, 0.5).ok());
  SimRunner runner(Simulation(std::move(match)), {});
  runner.advance(1);
  MatchState state;
  ASSERT_TRUE(runner.latestMatch(state));
  ASSERT_EQ(state.kites.size(), 2u);
  EXPECT_EQ(state.kites[1].state, sim::MatchKiteStatus::State::Cut);
  EXPECT_TRUE(state.finished);
  EXPECT_EQ(state.winner, 0);

  const debug::MatchHudData hud = makeMatchHud(state, duel.match, {"AI 0.7", "player 1 - mouse+keyboard"});
  ASSERT_EQ(hud.players.size(), 2u);
  EXPECT_EQ(hud.players[0].name, "red");
  EXPECT_EQ(hud.players[0].status, "WINNER");
  EXPECT_EQ(hud.players[1].status, "CUT");
  EXPECT_TRUE(hud.players[1].out);
  EXPECT_EQ(hud.players[1].pilot, "player 1 - mouse+keyboard");
  ASSERT_FALSE(hud.events.empty());
  EXPECT_EQ(hud.events.front(), "blue's line parted at 10 s");
  EXPECT_EQ(hud.events.back(), "red wins");
  // The time left stops at the finish: limit 120 s less the ~10 s played.
  EXPECT_NEAR(hud.timeLeftS, 110.0, 0.01);

  const debug::MatchResultsData results = makeResults(state, duel.match);
  EXPECT_EQ(results.title, "red wins");
  ASSERT_EQ(results.rows.size(), 2u);
  EXPECT_TRUE(results.rows[0].winner);
  EXPECT_EQ(results.rows[1].state, "cut");
  EXPECT_NEAR(results.rows[1].outAtS, 10.001, 1e-9);
  EXPECT_EQ(results.rows[1].score, state.kites[1].score);

  sim::WorldSnapshot before, after;
  runner.latest(before);
  ASSERT_TRUE(before.kites[1].cut);
  ASSERT_FALSE(before.kites[1].freeString.nodesWorldM.empty()) << "the kite keeps the line beyond the cut";
  // The world steps on behind the results: 4 s later the cut kite is well downwind
  // (+X; the wind is 6 m/s and the kite has nothing holding it back), the winner is not.
  runner.advance(4000);
  runner.latest(after);
  EXPECT_GT(after.kites[1].positionWorldM.x() - before.kites[1].positionWorldM.x(), 4.0);
  EXPECT_LT(std::abs(after.kites[0].positionWorldM.x() - before.kites[0].positionWorldM.x()), 4.0);
  MatchState later;
  runner.latestMatch(later);
  EXPECT_EQ(later.events.size(), state.events.size()) << "the match itself no longer changes";
  EXPECT_EQ(later.finishStateHash, state.finishStateHash);
  // With the live view the HUD follows the flyer's limp end: the pull at the hand is now
  // at most the weight of the line left in hand (30 m of line weighs well under 1 N;
  // the kite flew at 10-30 N).
  const debug::MatchHudData liveHud = makeMatchHud(later, duel.match, {}, &after);
  EXPECT_LT(liveHud.players[1].tensionN, 1.0);
  EXPECT_GT(liveHud.players[0].tensionN, 5.0);
  EXPECT_FALSE(liveHud.players[1].inContact);
}

// Pause, single step and restart work on a match the runner steps on its own thread.
// The waits poll for the state they expect (bounded, so a broken runner fails rather
// than hangs); nothing depends on how fast the machine is.
TEST(MatchMode, PauseStepAndRestartOnTheRunnersThread) {
  const assets::LoadedMatch duel = load("duel.json");
  SimRunner runner(Simulation(create(duel)), {});
  auto waitFor = [&](auto done) {
    for (int i = 0; i < 5000 && !done(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return done();
  };
  runner.start();
  ASSERT_TRUE(waitFor([&] { return runner.stats().steps >= 20; }));
  runner.setPaused(true);
  // The thread sees the pause at its next step boundary; once it has, nothing moves.
  std::uint64_t held = 0;
  ASSERT_TRUE(waitFor([&] {
    const std::uint64_t a = runner.stats().steps;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    held = runner.stats().steps;
    return a == held;
  }));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(runner.stats().steps, held);
  runner.requestSingleStep();
  EXPECT_TRUE(waitFor([&] { return runner.stats().steps == held + 1; }));
  MatchState state;
  runner.latestMatch(state);
  EXPECT_EQ(state.steps, held + 1) << "the match state follows the single step";
  // Restart: a fresh match from the launch, while paused.
  runner.replace(Simulation(create(duel)));
  EXPECT_TRUE(waitFor([&] {
    runner.latestMatch(state);
    return state.steps == 0;
  }));
  EXPECT_TRUE(state.events.empty());
  runner.setPaused(false);
  EXPECT_TRUE(waitFor([&] {
    runner.latestMatch(state);
    return state.steps > 5;
  }));
  runner.stop();
}

// The whole game through a real finish: the duel played to its cut (when that is depends
// on every digit of the wind; the match is chaotic), the results come up three seconds
// after it with the winner, and a replay starts the match again.
TEST(MatchMode, TheGameShowsTheResultsAfterTheDuelAndReplays) {
  GameOptions o = smallMatch("duel.json");
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  Game& g = **game;
  // Half a second at a time until the match is decided: found at most 0.5 s + a frame
  // after the deciding step, well inside the 3 s the cut kite is watched for.
  for (int i = 0; i < 400 && !g.matchState().finished; ++i) {
    g.advanceSimulation(0.5);
    g.runLockstep(1);
  }
  ASSERT_TRUE(g.matchState().finished);
  EXPECT_FALSE(g.resultsShown()) << "not yet: the kite that went out is still being watched";
  EXPECT_TRUE(g.shownResults().rows.empty());
  g.runLockstep(210);  // 3.5 s more: past the 3 s wait however soon the finish was found
  ASSERT_TRUE(g.resultsShown());
  const int winner = g.matchState().winner;
  ASSERT_TRUE(winner == 0 || winner == 1) << "the duel ends with a winner, not a draw";
  const int loser = 1 - winner;
  const std::string winnerName = winner == 0 ? "red" : "blue";
  EXPECT_EQ(g.shownResults().title, winnerName + " wins");
  ASSERT_EQ(g.shownResults().rows.size(), 2u);
  // The duel is chaotic: any change to the wind at the level of its solver's tolerance
  // moves when, and whether by a cut or a fall, blue or red goes out. Whichever it was,
  // the results and the HUD must say it as the match recorded it.
  const sim::MatchKiteStatus::State out = g.matchState().kites[static_cast<std::size_t>(loser)].state;
  ASSERT_TRUE(out == sim::MatchKiteStatus::State::Cut || out == sim::MatchKiteStatus::State::Grounded);
  const bool cut = out == sim::MatchKiteStatus::State::Cut;
  EXPECT_EQ(g.shownResults().rows[static_cast<std::size_t>(loser)].state, cut ? "cut" : "grounded");
  EXPECT_EQ(g.shownMatchHud().players[static_cast<std::size_t>(loser)].status, cut ? "CUT" : "grounded");
  EXPECT_EQ(g.shownMatchHud().players[static_cast<std::size_t>(winner)].status, "WINNER");
  ASSERT_TRUE(g.replayMatch().ok());
  g.runLockstep(2);
  EXPECT_FALSE(g.matchState().finished);
  EXPECT_FALSE(g.resultsShown());
  EXPECT_LT(g.matchState().timeS, 0.1);
  EXPECT_EQ(g.shownMatchHud().players[static_cast<std::size_t>(loser)].status, "flying");
  EXPECT_EQ(g.renderer().glErrorCount(), 0u);
}

TEST(MatchMode, EventsReadAsSentences) {
  const std::vector<std::string> names{"red", "blue", "green"};
  EXPECT_EQ(describeEvent({42.2, sim::MatchEvent::Type::Cut, 0, 1}, names), "blue cut red at 42 s");
  EXPECT_EQ(describeEvent({50.0, sim::MatchEvent::Type::Grounded, 2, -1}, names), "green hit the ground at 50 s");
  EXPECT_EQ(describeEvent({60.0, sim::MatchEvent::Type::Winner, 1, -1}, names), "blue wins");
  EXPECT_EQ(describeEvent({120.0, sim::MatchEvent::Type::TimeUp, -1, -1}, names), "time up at 120 s");
}

TEST(MatchMode, PlayersAndDevicesInOrder) {
  assets::LoadedMatch melee = load("melee.json");
  applyPlayerCount(melee.match, 3);
  EXPECT_EQ(humanKites(melee.match), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(deviceKinds(3, "mouse", {}), (std::vector<std::string>{"mouse", "controller", "controller"}));
  EXPECT_EQ(deviceKinds(2, "mouse", {"controller", "osc"}), (std::vector<std::string>{"controller", "osc"}));
  applyPlayerCount(melee.match, 0);
  EXPECT_TRUE(humanKites(melee.match).empty());
  // A flyer named for a colour wears it; others take the palette.
  EXPECT_GT(teamColour("red", 5).r, 0.8f);
  EXPECT_GT(teamColour("blue", 0).b, 0.8f);
  EXPECT_NE(teamColour("kite 1", 0).g, teamColour("kite 2", 1).g);
}

TEST(MatchMode, DuelAndMeleeRenderHeadlessWithoutGlErrors) {
  for (const char* name : {"duel.json", "melee.json"}) {
    GameOptions o = smallMatch(name);
    o.overlays = {"all"};
    auto game = Game::create(o);
    ASSERT_TRUE(game.ok()) << game.error().describe();
    EXPECT_TRUE((*game)->matchMode());
    EXPECT_EQ((*game)->camera(), render::CameraMode::Match) << "a match starts in the match view";
    for (auto camera : {render::CameraMode::Match, render::CameraMode::Flyer, render::CameraMode::Chase, render::CameraMode::Orbit}) {
      (*game)->setCamera(camera);
      (*game)->runLockstep(3);
    }
    EXPECT_EQ((*game)->renderer().glErrorCount(), 0u) << name << ": " << (*game)->renderer().lastGlError();
    EXPECT_TRUE((*game)->matchState().active);
    EXPECT_EQ((*game)->shownMatchHud().players.size(), (*game)->matchDef()->kites.size());
    EXPECT_TRUE((*game)->replayMatch().ok());
    (*game)->runLockstep(2);
    EXPECT_EQ((*game)->renderer().glErrorCount(), 0u) << name;
  }
}

// Over a stretch of the melee (six kites, launch, climb and the first fights), every
// kite still flying and every flyer projects inside the frame on every frame.
TEST(MatchMode, TheMatchViewKeepsEveryKiteInFrame) {
  GameOptions o = smallMatch("melee.json");
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  Game& g = **game;
  const int w = g.renderer().widthPx(), h = g.renderer().heightPx();
  int checked = 0;
  for (int frame = 0; frame < 360; ++frame) {  // 6 s of match: the launch and the climb
    g.runLockstep(1);
    const sim::WorldSnapshot& view = g.shownSnapshot();
    for (std::size_t i = 0; i < view.kites.size(); ++i) {
      std::vector<Vec3> points{view.kites[i].sample.handPositionM};
      if (!view.kites[i].cut) points.push_back(view.kites[i].positionWorldM);
      for (const Vec3& p : points) {
        const auto px = g.renderer().project(p);
        ASSERT_TRUE(px.has_value()) << "frame " << frame << " kite " << i << " behind the camera";
        EXPECT_GE(px->x(), 0.0) << "frame " << frame << " kite " << i;
        EXPECT_LE(px->x(), w) << "frame " << frame << " kite " << i;
        EXPECT_GE(px->y(), 0.0) << "frame " << frame << " kite " << i;
        EXPECT_LE(px->y(), h) << "frame " << frame << " kite " << i;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 360 * 6);
}

// A still frame of one snapshot does not move the smoothed view; a kite that jumps
// away is still in frame on the very next frame (the view backs off at once).
TEST(MatchMode, TheMatchCameraIsSteadyAndNeverLosesAKite) {
  const assets::LoadedMatch duel = load("duel.json");
  auto match = create(duel);
  ASSERT_NE(match, nullptr);
  for (int i = 0; i < 5000; ++i) match->step();
  sim::WorldSnapshot snap;
  match->world().snapshot(snap);
  render::MatchCamera camera;
  const double aspect = 16.0 / 9.0;
  const render::Camera first = camera.update(snap, aspect, 1.0 / 60.0);
  const render::Camera again = camera.update(snap, aspect, 1.0 / 60.0);
  EXPECT_LT((again.eyeM - first.eyeM).norm(), 1e-9);
  auto ndc = [&](const render::Camera& c, const Vec3& p) {
    const Eigen::Vector4d q = render::projectionMatrix(c, aspect) * render::viewMatrix(c) * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    return Vec3(q.x() / q.w(), q.y() / q.w(), q.w());
  };
  snap.kites[0].positionWorldM += Vec3(30.0, 20.0, -25.0);
  const render::Camera jumped = camera.update(snap, aspect, 1.0 / 60.0);
  for (const auto& k : snap.kites) {
    const Vec3 q = ndc(jumped, k.positionWorldM);
    EXPECT_GT(q.z(), 0.0);
    EXPECT_LE(std::abs(q.x()), 1.0);
    EXPECT_LE(std::abs(q.y()), 1.0);
  }
}

// A match file that is missing or wrong is an error naming the file, not a crash.
TEST(MatchMode, ABadMatchFileIsAClearError) {
  GameOptions o = smallMatch("duel.json");
  o.match = "/nonexistent/no-such-match.json";
  auto game = Game::create(o);
  ASSERT_FALSE(game.ok());
  EXPECT_NE(game.error().describe().find("no-such-match.json"), std::string::npos) << game.error().describe();
  // A scenario is not a match.
  o.match = (std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/steady-flight.json").string();
  auto scenario = Game::create(o);
  ASSERT_FALSE(scenario.ok());
  EXPECT_NE(scenario.error().describe().find("steady-flight.json"), std::string::npos) << scenario.error().describe();
}

TEST(MatchMode, MorePeopleThanDevicesFallsBackToAiWithAMessage) {
  GameOptions o = smallMatch("duel.json");
  o.players = 2;  // player 2 would need a game controller; a headless machine has none
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  Game& g = **game;
  EXPECT_EQ(g.humanKites(), std::vector<std::size_t>{0});
  ASSERT_NE(g.matchDef(), nullptr);
  EXPECT_EQ(g.matchDef()->kites[0].pilot.kind, sim::PilotDef::Kind::Player);
  EXPECT_EQ(g.matchDef()->kites[1].pilot.kind, sim::PilotDef::Kind::Ai);
  bool said = false;
  for (const auto& w : g.warnings()) said |= w.find("player 2") != std::string::npos && w.find("AI pilot") != std::string::npos;
  EXPECT_TRUE(said) << "the message names the player and says who flies the kite";
  g.runLockstep(3);
  EXPECT_EQ(g.renderer().glErrorCount(), 0u);
  EXPECT_EQ(g.shownMatchHud().players[0].pilot.rfind("player 1", 0), 0u) << g.shownMatchHud().players[0].pilot;
  EXPECT_EQ(g.shownMatchHud().players[1].pilot.rfind("AI", 0), 0u) << g.shownMatchHud().players[1].pilot;
}

// Player 2 on an OSC haptic device: the device is opened on its own port, and the kite is theirs.
TEST(MatchMode, ThePlayersDevicesCanBeOsc) {
  GameOptions o = smallMatch("duel.json");
  o.players = 2;
  o.devices = {"mouse", "osc"};
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  EXPECT_EQ((*game)->humanKites(), (std::vector<std::size_t>{0, 1}));
  (*game)->runLockstep(2);
  EXPECT_NE((*game)->shownMatchHud().players[1].pilot.find("player 2"), std::string::npos) << (*game)->shownMatchHud().players[1].pilot;
  EXPECT_EQ((*game)->renderer().glErrorCount(), 0u);
}

TEST(MatchMode, TheSecondPlayerTakesAConnectedController) {
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError();
  // A virtual game controller (SDL 2.24+), plugged in before the match starts.
  const int index = test::attachVirtualGameController();
  ASSERT_GE(index, 0) << SDL_GetError();
  {
    GameOptions o = smallMatch("duel.json");
    o.players = 2;
    auto game = Game::create(o);
    ASSERT_TRUE(game.ok()) << game.error().describe();
    EXPECT_EQ((*game)->humanKites(), (std::vector<std::size_t>{0, 1}));
    EXPECT_EQ((*game)->matchDef()->kites[1].pilot.kind, sim::PilotDef::Kind::Player);
    (*game)->runLockstep(3);
    EXPECT_EQ((*game)->shownMatchHud().players[1].pilot.rfind("player 2", 0), 0u) << (*game)->shownMatchHud().players[1].pilot;
    // Unplugged mid-match: said, and the game goes on.
    SDL_JoystickDetachVirtual(index);
    (*game)->runLockstep(3);
    bool said = false;
    for (const auto& w : (*game)->warnings()) said |= w.find("disconnected") != std::string::npos;
    EXPECT_TRUE(said);
    EXPECT_EQ((*game)->renderer().glErrorCount(), 0u);
  }
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER);
}

}  // namespace
}  // namespace tako::game
