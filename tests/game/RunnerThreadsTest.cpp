// The game's threads, all at once, for ThreadSanitizer (`./tako test --tsan` runs this
// file's label, game_threads): game/SimRunner's simulation thread stepping a World or a
// kenka-dako Match, one haptics::ServoLoop thread per player with its HandExchange, the
// snapshot and MatchState triple buffers read here (the render thread's side), and
// pause, single step, reset, snapshot options and a servo restart sent from here as the
// game's UI sends them. GL-free: SimRunner.cpp is compiled into this test alone, so the
// sanitized build needs neither the renderer nor the UI.
//
// Every wait polls for the state it expects with a generous bound (a broken runner fails
// instead of hanging); nothing asserts how fast the machine or the sanitizer is.
#include "SimRunner.h"

#include "tako/assets/MatchLoader.h"
#include "tako/assets/ScenarioLoader.h"
#include "tako/haptics/MouseKeyboardDevice.h"
#include "tako/haptics/ScriptedDevice.h"
#include "tako/haptics/ServoLoop.h"

#include "support/WaitFor.h"
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <thread>

namespace tako::game {
namespace {

using tako::test::waitFor;

// Waits until the paused runner's thread has stopped stepping and returns its step count.
// The thread sees a pause between two batches of steps, and a thread the shared machine
// preempts in mid-batch looks still for a while: "still" is no step for 100 ms.
std::uint64_t waitUntilStill(SimRunner& runner) {
  std::uint64_t held = 0;
  EXPECT_TRUE(waitFor([&] {
    const std::uint64_t before = runner.stats().steps;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    held = runner.stats().steps;
    return before == held;
  })) << "the paused runner kept stepping";
  return held;
}

// Pauses the runner and, once it is still, asks for a single step: the step count after
// that step (more than where the pause held it), with the runner still again.
std::uint64_t pauseThenSingleStep(SimRunner& runner) {
  runner.setPaused(true);
  const std::uint64_t held = waitUntilStill(runner);
  runner.requestSingleStep();
  EXPECT_TRUE(waitFor([&] { return runner.stats().steps > held; })) << "the single step was not taken";
  const std::uint64_t stepped = waitUntilStill(runner);
  EXPECT_GT(stepped, held);
  return stepped;
}

std::filesystem::path contentFile(const char* relative) { return std::filesystem::path(TAKO_SOURCE_DIR) / "content" / relative; }

// A stylus that sways side to side and back forever (device frame, a few cm), so every
// servo tick publishes a new hand target.
haptics::ScriptDef swayingStylus() {
  haptics::ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.25, Vec3(0.03, 0.0, 0.02), 0, 0.0});
  script.waypoints.push_back({0.5, Vec3(-0.03, 0.0, 0.0), 0, 0.0});
  script.waypoints.push_back({0.75, Vec3::Zero(), 0, 0.0});
  script.loop = true;
  return script;
}

// One person's device: the scripted stylus, its exchange and its servo loop centred on
// the hand's start (relative to the flyer, world axes).
struct Player {
  explicit Player(const Vec3& handFromFlyerM) : device(swayingStylus()) {
    def.mapping.originWorldM = handFromFlyerM;
  }
  haptics::ScriptedDevice device;
  haptics::HandExchange exchange;
  haptics::ServoDef def;
  std::unique_ptr<haptics::ServoLoop> servo;

  ::testing::AssertionResult start() {
    if (auto s = device.open(); !s.ok()) return ::testing::AssertionFailure() << s.error().describe();
    servo = std::make_unique<haptics::ServoLoop>(device, exchange, def);
    if (auto s = servo->start(); !s.ok()) return ::testing::AssertionFailure() << s.error().describe();
    return ::testing::AssertionSuccess();
  }
};

std::unique_ptr<sim::World> steadyFlight() {
  auto def = assets::loadWorldDef(contentFile("scenarios/steady-flight.json"));
  EXPECT_TRUE(def.ok()) << def.error().describe();
  if (!def.ok()) return nullptr;
  auto world = sim::World::create(*def);
  EXPECT_TRUE(world.ok()) << world.error().describe();
  return world.ok() ? std::move(*world) : nullptr;
}

// Free flight as `./tako play` runs it: the simulation thread and one servo thread talk
// through the exchange while this thread reads snapshots (with the element and wind
// overlays switched on and off), pauses, single-steps, resets the world, and restarts
// the servo loop on the same exchange (what the game does when the flyer's hand moves).
TEST(RunnerThreads, FreeFlightWithAServoLoopPauseStepResetAndServoRestart) {
  auto world = steadyFlight();
  ASSERT_NE(world, nullptr);
  Player player(world->kiteSample(0).handPositionM - world->flyerPositionM());
  ASSERT_TRUE(player.start());
  SimRunner runner(std::move(world), &player.exchange);
  runner.start();

  sim::WorldSnapshot snapshot;
  haptics::ServoReport report;
  int toggles = 0;
  // The tension reaches the servo thread and the servo's commands reach the simulation,
  // while the overlays' options change under the running thread.
  ASSERT_TRUE(waitFor([&] {
    runner.setSnapshotOptions((toggles & 1) != 0, (toggles & 2) != 0);
    ++toggles;
    runner.latest(snapshot);
    player.servo->latestReport(report);
    return snapshot.steps >= 200 && report.feedbackSequence > 0 && report.commandSequence > 0;
  }));
  EXPECT_EQ(snapshot.kites.size(), 1u);
  EXPECT_TRUE(allFinite(snapshot.kites[0].positionWorldM));

  // Pause: once the thread has seen it nothing moves; a single step moves it on, and the
  // snapshot follows (the step counter moves before the snapshot is published).
  const std::uint64_t stepped = pauseThenSingleStep(runner);
  EXPECT_TRUE(waitFor([&] {
    runner.latest(snapshot);
    return snapshot.steps == stepped;
  })) << "the snapshot follows the single step";

  // Reset while paused: the new world is taken at the next boundary, from step 0.
  auto fresh = steadyFlight();
  ASSERT_NE(fresh, nullptr);
  runner.replaceWorld(std::move(fresh));
  ASSERT_TRUE(waitFor([&] {
    runner.latest(snapshot);
    return snapshot.steps == 0;
  }));
  runner.setPaused(false);

  // The servo loop is replaced on the same exchange while the simulation runs.
  player.servo->stop();
  const std::uint64_t firstLoopTicks = player.servo->stats().ticks;
  EXPECT_GT(firstLoopTicks, 0u);
  player.servo = std::make_unique<haptics::ServoLoop>(player.device, player.exchange, player.def);
  ASSERT_TRUE(player.servo->start().ok());
  report = haptics::ServoReport{};
  ASSERT_TRUE(waitFor([&] {
    runner.latest(snapshot);
    player.servo->latestReport(report);
    return snapshot.steps >= 100 && report.feedbackSequence > 0;
  }));
  runner.stop();
  player.servo->stop();
  const SimStats stats = runner.stats();
  EXPECT_EQ(stats.status, sim::RunStatus::Ok);
  EXPECT_GT(player.device.forcesWritten(), 0u) << "the device felt the line";
}

// The default play: the mouse. This thread is the game's event loop: it drags the hand,
// turns the wheel, holds a reel key and reads the force to show, while the servo thread
// reads the device and the simulation thread flies the kite.
TEST(RunnerThreads, TheMouseDrivenFromTheEventLoopFliesTheKite) {
  auto world = steadyFlight();
  ASSERT_NE(world, nullptr);
  const Vec3 handFromFlyerM = world->kiteSample(0).handPositionM - world->flyerPositionM();
  haptics::MouseKeyboardDevice mouse;
  ASSERT_TRUE(mouse.open().ok());
  haptics::HandExchange exchange;
  haptics::ServoDef def;
  def.mapping.originWorldM = handFromFlyerM;
  haptics::ServoLoop servo(mouse, exchange, def);
  ASSERT_TRUE(servo.start().ok());
  SimRunner runner(std::move(world), &exchange);
  runner.start();
  sim::WorldSnapshot snapshot;
  Vec3 shownN = Vec3::Zero();
  bool shown = false;
  int frame = 0;
  ASSERT_TRUE(waitFor([&] {
    // One "frame" of events: a drag to and fro, a wheel click, the reel key now and then.
    mouse.dragButton(true);
    mouse.mouseMotion((frame / 20) % 2 == 0 ? 3.0 : -3.0, (frame / 30) % 2 == 0 ? -2.0 : 2.0);
    if (frame % 50 == 0) mouse.mouseWheel(frame % 100 == 0 ? 1.0 : -1.0);
    mouse.reelKeys(frame % 200 < 20, false);
    if (mouse.shownForce(shownN)) shown = true;
    ++frame;
    runner.latest(snapshot);
    return snapshot.steps >= 300 && shown && frame >= 100;
  }));
  mouse.dragButton(false);
  runner.stop();
  servo.stop();
  EXPECT_TRUE(allFinite(shownN));
  EXPECT_EQ(runner.stats().status, sim::RunStatus::Ok);
  EXPECT_GT(servo.stats().ticks, 0u);
}

// Kenka-dako with two people: the simulation thread steps the Match, one servo thread
// per player moves that player's kite, and this thread reads the match state the HUD
// shows (statuses, events) and the snapshots, then pauses, single-steps and restarts
// the match as the results screen's replay does.
TEST(RunnerThreads, DuelWithTwoServoLoopsPauseStepAndRestart) {
  auto loaded = assets::loadMatchFile(contentFile("matches/duel.json"));
  ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
  for (auto& kite : loaded->match.kites) kite.pilot.kind = sim::PilotDef::Kind::Player;
  auto create = [&]() -> std::unique_ptr<sim::Match> {
    auto match = sim::Match::create(loaded->match, loaded->world);
    EXPECT_TRUE(match.ok()) << match.error().describe();
    return match.ok() ? std::move(*match) : nullptr;
  };
  auto first = create();
  ASSERT_NE(first, nullptr);
  ASSERT_EQ(first->kiteCount(), 2u);
  Player red(loaded->match.scenario.kites[0].handM);
  Player blue(loaded->match.scenario.kites[1].handM);
  ASSERT_TRUE(red.start());
  ASSERT_TRUE(blue.start());
  SimRunner runner(Simulation(std::move(first)), {HandLink{0, &red.exchange}, HandLink{1, &blue.exchange}});
  runner.start();

  MatchState state;
  sim::WorldSnapshot snapshot;
  haptics::ServoReport redReport, blueReport;
  ASSERT_TRUE(waitFor([&] {
    runner.latestMatch(state);
    runner.latest(snapshot);
    red.servo->latestReport(redReport);
    blue.servo->latestReport(blueReport);
    return state.steps >= 200 && redReport.feedbackSequence > 0 && blueReport.feedbackSequence > 0;
  }));
  EXPECT_TRUE(state.active);
  ASSERT_EQ(state.kites.size(), 2u);
  EXPECT_EQ(snapshot.kites.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_TRUE(allFinite(snapshot.kites[i].sample.handPositionM)) << i;

  const std::uint64_t stepped = pauseThenSingleStep(runner);
  EXPECT_TRUE(waitFor([&] {
    runner.latestMatch(state);
    return state.steps == stepped;
  })) << "the match state follows the single step";

  // Replay: a fresh match from the launch replaces the running one; the links stay.
  runner.replace(Simulation(create()));
  ASSERT_TRUE(waitFor([&] {
    runner.latestMatch(state);
    return state.steps == 0;
  }));
  EXPECT_TRUE(state.events.empty());
  runner.setPaused(false);
  ASSERT_TRUE(waitFor([&] {
    runner.latestMatch(state);
    return state.steps >= 100;
  }));
  runner.stop();
  red.servo->stop();
  blue.servo->stop();
  EXPECT_GT(red.device.forcesWritten(), 0u);
  EXPECT_GT(blue.device.forcesWritten(), 0u);
}

}  // namespace
}  // namespace tako::game
