// A haptic device flies a kite, end to end on one machine: tako-haptic-sim's device
// code plays a stylus over OSC on loopback → OscDevice → the servo loop (mapping,
// speed clamp) → HandExchange → sim::World moves the flyer's hand → the string's
// tension at the hand → HandExchange → force shaping (β_F, clamp) → OSC → the device.
// The servo runs on a fake clock, one tick per simulation step, so nothing depends on
// real timing; only the loopback waits are bounded.

#include "HapticSim.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/haptics/Haptics.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace tako {
namespace {

constexpr int kWaitMs = 2000;  // bounds a hung loopback only; asserts nothing about time

TEST(HapticFlight, DevicePullsTheLineAndFeelsTheTension) {
  auto def = assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/steady-flight.json");
  ASSERT_TRUE(def.ok()) << def.error().describe();
  auto created = sim::World::create(*def);
  ASSERT_TRUE(created.ok()) << created.error().describe();
  sim::World& world = **created;
  // Let the kite climb to its steady flight first (the launch takes about 10 s).
  while (world.timeS() < 15.0) ASSERT_EQ(world.step(), sim::RunStatus::Ok) << world.statusMessage();
  const double heldTensionN = world.kiteSample(0).tensionAtHandN;
  const Vec3 handStart = world.kiteSample(0).handPositionM - world.flyerPositionM();

  // The device: its centre is the hand's start; world X = −device z (the flyer faces downwind).
  haptics::OscDevice device;
  ASSERT_TRUE(device.open().ok());
  haptics::HandExchange exchange;
  haptics::ServoDef servoDef;
  servoDef.mapping.originWorldM = handStart;  // hand targets are relative to where the flyer stands
  haptics::ServoLoop servo(device, exchange, servoDef);

  // The stylus is pushed away (device +z) by 10 cm over 2 s: the hand walks 1 m upwind.
  hapticsim::HapticSimDef simDef;
  simDef.takoPort = device.port();
  simDef.mode = hapticsim::Mode::Script;
  haptics::ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.5, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({2.5, Vec3(0.0, 0.0, 0.1), 0, 0.0});
  script.waypoints.push_back({10.0, Vec3(0.0, 0.0, 0.1), 0, 0.0});
  simDef.script = script;
  auto stylus = hapticsim::HapticSim::create(simDef);
  ASSERT_TRUE(stylus.ok()) << stylus.error().describe();
  ASSERT_TRUE(stylus->sendHello().ok());

  const double dt = world.scenario().dtS;
  std::uint64_t feedbackSequence = 0;
  double peakTensionN = 0.0, peakForceN = 0.0, worstForceErrorN = 0.0;
  const auto& shaping = servoDef.shaping;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    ASSERT_TRUE(stylus->step(t, dt).ok());
    ASSERT_TRUE(device.waitForInput(kWaitMs));
    servo.tick(t);
    // The simulation side of the wiring (what the game's sim thread does each step).
    haptics::HandCommand command;
    if (exchange.latestCommand(command) && command.sequence != 0)
      world.setHandInput(0, command.targetWorldM, command.reelRateMps);
    ASSERT_EQ(world.step(), sim::RunStatus::Ok) << world.statusMessage();
    const sim::KiteSample& s = world.kiteSample(0);
    haptics::HandFeedback feedback;
    feedback.tensionN = s.tensionAtHandN;
    feedback.directionWorld = s.lineDirectionAtHand;
    feedback.simTimeS = world.timeS();
    feedback.sequence = ++feedbackSequence;
    exchange.publishFeedback(feedback);
    ASSERT_TRUE(stylus->waitForForce(kWaitMs));
    stylus->receiveForces(t);
    const double forceN = stylus->forceN().norm();
    ASSERT_TRUE(std::isfinite(forceN));
    ASSERT_LE(forceN, 3.3 + 1e-6);  // an Omni-class device's maximum, never exceeded
    peakTensionN = std::max(peakTensionN, s.tensionAtHandN);
    peakForceN = std::max(peakForceN, forceN);
    // Past the ramp-in (0.5 s), the force is β_F × tension (clamped), give or take what
    // the tension changes within the shaper's 0.8 ms low-pass and one servo tick.
    if (t > 1.0) {
      const double expected = std::min(3.3, shaping.betaF * s.tensionAtHandN);
      worstForceErrorN = std::max(worstForceErrorN, std::abs(forceN - expected));
    }
  }
  // The hand followed the stylus: 10 cm × scale 10 = 1 m upwind (−X), within float OSC
  // precision and the 1 mm the speed clamp can lag.
  const Vec3 hand = world.kiteSample(0).handPositionM - world.flyerPositionM();
  EXPECT_NEAR(hand.x(), handStart.x() - 1.0, 0.01);
  EXPECT_NEAR(hand.y(), handStart.y(), 0.01);
  // Walking the line upwind raises the airflow and the pull (the paper's §5): at 0.5 m/s
  // on a 7 m/s wind, at least 5 % more than when held (the force ∝ U² gives ~15 %).
  EXPECT_GT(peakTensionN, 1.05 * heldTensionN) << "held " << heldTensionN << " N";
  // The device felt it: the shaped force tracked β_F × tension to 0.05 N (β_F·ΔT over
  // 1–2 ms of a tension changing by < 10 N/s is < 0.003 N; the rest is the low-pass).
  EXPECT_LT(worstForceErrorN, 0.05);
  EXPECT_GT(peakForceN, 0.5 * shaping.betaF * heldTensionN);
  EXPECT_TRUE(device.connected());
}

}  // namespace
}  // namespace tako
