#include "TestServo.h"

#include "HapticSim.h"

#include "tako/haptics/OscDevice.h"
#include "tako/haptics/OscProtocol.h"
#include "tako/haptics/ServoLoop.h"

#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace tako::haptics {
namespace {

constexpr double kDtS = 0.001;
// Waiting for a loopback datagram: only bounds a hung test, never asserts timing.
constexpr int kWaitMs = 2000;
// OSC carries float32: 1e-6 relative (2^-23 ≈ 1.2e-7 per value, times the mapping's scale 10).
constexpr double kFloatTolM = 1e-5;

using test::identityServo;

struct OscRig {
  OscRig() : servo(device, exchange, identityServo()) {}
  OscDevice device;
  HandExchange exchange;
  ServoLoop servo;
  bool opened = device.open().ok();  // after the members it uses
  std::uint64_t feedbackSequence = 0;
  void publish(double tensionN) {
    HandFeedback f;
    f.tensionN = tensionN;
    f.directionWorld = Vec3::UnitX();
    f.sequence = ++feedbackSequence;
    exchange.publishFeedback(f);
  }
  HandCommand command() {
    HandCommand c;
    exchange.latestCommand(c);
    return c;
  }
};

hapticsim::HapticSimDef scriptedSim(std::uint16_t port) {
  hapticsim::HapticSimDef def;
  def.takoPort = port;
  def.mode = hapticsim::Mode::Script;
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.5, Vec3(0.05, 0.0, -0.02), 0, 0.0});
  script.waypoints.push_back({10.0, Vec3(0.05, 0.0, -0.02), 0, 0.0});
  def.script = script;
  return def;
}

TEST(Osc, CodecRoundTripAndRejectsTruncation) {
  OscMessage m{osc::kStatePath, osc::kStateTypes, {}};
  m.args.push_back(OscArg::int32(42));
  for (int k = 0; k < 6; ++k) m.args.push_back(OscArg::float32(0.25f * static_cast<float>(k)));
  m.args.push_back(OscArg::int32(3));
  m.args.push_back(OscArg::float32(-1.5f));
  auto bytes = encodeOsc(m);
  ASSERT_TRUE(bytes.ok());
  OscMessage back;
  ASSERT_EQ(decodeOsc(bytes->data(), bytes->size(), back), OscDecode::Ok);
  EXPECT_EQ(back.path, m.path);
  EXPECT_EQ(back.types, m.types);
  EXPECT_EQ(back.args[0].i, 42);
  EXPECT_EQ(back.args[6].f, 1.25f);
  EXPECT_EQ(back.args[8].f, -1.5f);
  EXPECT_EQ(decodeOsc(bytes->data(), bytes->size() - 4, back), OscDecode::Malformed);
  const std::uint8_t junk[] = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_EQ(decodeOsc(junk, sizeof junk, back), OscDecode::Malformed);
}

TEST(Osc, HapticSimMovesTheHandAndTensionComesBackAsForce) {
  OscRig rig;
  ASSERT_TRUE(rig.opened);
  ASSERT_NE(rig.device.port(), 0);
  auto sim = hapticsim::HapticSim::create(scriptedSim(rig.device.port()));
  ASSERT_TRUE(sim.ok()) << sim.error().describe();
  ASSERT_TRUE(sim->sendHello().ok());
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kDtS;
    ASSERT_TRUE(sim->step(t, kDtS).ok());
    ASSERT_TRUE(rig.device.waitForInput(kWaitMs));
    rig.publish(10.0);
    rig.servo.tick(t);
    ASSERT_TRUE(sim->waitForForce(kWaitMs));
    sim->receiveForces(t);
    if (k == 250) {
      // Mid-motion, the hand target is 10 × the device position it was just sent.
      const HandCommand c = rig.command();
      EXPECT_NEAR(c.targetWorldM.x(), 10.0 * sim->positionM().x(), kFloatTolM);
      EXPECT_NEAR(c.targetWorldM.z(), 10.0 * sim->positionM().z(), kFloatTolM);
      EXPECT_GT(c.targetWorldM.x(), 0.2);
    }
  }
  EXPECT_TRUE(rig.device.connected());
  const HandCommand c = rig.command();
  EXPECT_NEAR(c.targetWorldM.x(), 0.5, kFloatTolM);
  EXPECT_NEAR(c.targetWorldM.y(), 1.0, kFloatTolM);
  EXPECT_NEAR(c.targetWorldM.z(), -0.2, kFloatTolM);
  // β_F · 10 N = 1.5 N along the string (+X, the identity mapping's device +x), past the ramp.
  EXPECT_NEAR(sim->forceN().x(), 1.5, 1e-5);
  EXPECT_NEAR(sim->forceN().y(), 0.0, 1e-7);
  EXPECT_EQ(sim->stats().forcesReceived, 1000u);
  EXPECT_EQ(sim->stats().lastEcho, 1000);  // the force of tick k answers state k
  const OscStats s = rig.device.stats();
  EXPECT_EQ(s.accepted, 1001u);  // hello + 1000 states
  EXPECT_EQ(s.malformed + s.wrongTypes + s.outOfRange + s.stale + s.unknownAddress, 0u);
  // Bye: unplugged at once, and the hand holds.
  ASSERT_TRUE(sim->sendBye().ok());
  ASSERT_TRUE(rig.device.waitForInput(kWaitMs));
  rig.servo.tick(1.0);
  EXPECT_FALSE(rig.device.connected());
}

TEST(Osc, SpringHeldHandIsPulledByTheStringForce) {
  OscRig rig;
  ASSERT_TRUE(rig.opened);
  hapticsim::HapticSimDef def;
  def.takoPort = rig.device.port();
  def.mode = hapticsim::Mode::Spring;
  auto sim = hapticsim::HapticSim::create(def);
  ASSERT_TRUE(sim.ok());
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDtS;
    ASSERT_TRUE(sim->step(t, kDtS).ok());
    ASSERT_TRUE(rig.device.waitForInput(kWaitMs));
    rig.publish(20.0);
    rig.servo.tick(t);
    ASSERT_TRUE(sim->waitForForce(kWaitMs));
    sim->receiveForces(t);
  }
  // Statics of the hand: k x = F → x = 3.0 N / 150 N/m = 2 cm toward the kite, and the
  // hand target follows it ×10. 3 s is > 20 time constants of the damped hand (2m/c = 0.1 s).
  EXPECT_NEAR(sim->forceN().x(), 3.0, 1e-5);
  EXPECT_NEAR(sim->positionM().x(), 0.02, 1e-5);
  EXPECT_NEAR(rig.command().targetWorldM.x(), 0.2, 1e-4);
}

TEST(Osc, BadInputIsDroppedAndCounted) {
  OscRig rig;
  ASSERT_TRUE(rig.opened);
  auto attacker = OscSocket::bindLoopback(0);
  ASSERT_TRUE(attacker.ok());
  OscEndpoint tako;
  tako.port = rig.device.port();
  auto state = [](std::int32_t seq, float x, std::int32_t buttons = 0) {
    return OscMessage{osc::kStatePath, osc::kStateTypes,
                      {OscArg::int32(seq), OscArg::float32(x), OscArg::float32(0), OscArg::float32(0), OscArg::float32(0),
                       OscArg::float32(0), OscArg::float32(0), OscArg::int32(buttons), OscArg::float32(0)}};
  };
  double t = 0.0;
  auto deliver = [&](const std::function<void()>& send) {
    send();
    ASSERT_TRUE(rig.device.waitForInput(kWaitMs));
    rig.servo.tick(t);
    t += kDtS;
  };
  deliver([&] { ASSERT_TRUE(attacker->send(tako, state(10, 0.01f)).ok()); });
  ASSERT_TRUE(rig.device.connected());
  // The hand starts at the origin and reaches the first state (0.1 m away) within the speed clamp.
  for (int k = 0; k < 20; ++k, t += kDtS) rig.servo.tick(t);
  const double heldX = rig.command().targetWorldM.x();
  EXPECT_NEAR(heldX, 0.1, kFloatTolM);

  const std::uint8_t junk[] = {0xde, 0xad, 0xbe, 0xef, 0x00, 0x01};
  deliver([&] { ASSERT_TRUE(attacker->sendRaw(tako, junk, sizeof junk).ok()); });
  const std::uint8_t bundle[] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
  deliver([&] { ASSERT_TRUE(attacker->sendRaw(tako, bundle, sizeof bundle).ok()); });
  EXPECT_EQ(rig.device.stats().malformed, 2u);

  OscMessage wrong{osc::kStatePath, "sss", {}};
  for (int k = 0; k < 3; ++k) {
    OscArg a;
    a.type = 's';
    a.s = "x";
    wrong.args.push_back(a);
  }
  deliver([&] { ASSERT_TRUE(attacker->send(tako, wrong).ok()); });
  OscMessage wrongForce{osc::kHelloPath, "i", {OscArg::int32(1)}};
  deliver([&] { ASSERT_TRUE(attacker->send(tako, wrongForce).ok()); });
  EXPECT_EQ(rig.device.stats().wrongTypes, 2u);

  deliver([&] { ASSERT_TRUE(attacker->send(tako, state(11, std::numeric_limits<float>::quiet_NaN())).ok()); });
  deliver([&] { ASSERT_TRUE(attacker->send(tako, state(12, 5.0f)).ok()); });          // 5 m: beyond any workspace
  deliver([&] { ASSERT_TRUE(attacker->send(tako, state(13, 0.02f, -1)).ok()); });     // negative buttons
  OscMessage hugeHello{osc::kHelloPath, osc::kHelloTypes, {OscArg::float32(0.1f), OscArg::float32(1e9f), OscArg::float32(700.0f)}};
  deliver([&] { ASSERT_TRUE(attacker->send(tako, hugeHello).ok()); });
  EXPECT_EQ(rig.device.stats().outOfRange, 4u);
  EXPECT_EQ(rig.device.limits().maxForceN, 3.3);  // the bad hello changed nothing

  deliver([&] { ASSERT_TRUE(attacker->send(tako, state(9, 0.03f)).ok()); });  // older than 10
  EXPECT_EQ(rig.device.stats().stale, 1u);
  OscMessage unknown{"/tako/device/selfdestruct", "i", {OscArg::int32(1)}};
  deliver([&] { ASSERT_TRUE(attacker->send(tako, unknown).ok()); });
  EXPECT_EQ(rig.device.stats().unknownAddress, 1u);
  // None of it moved the hand.
  EXPECT_EQ(rig.command().targetWorldM.x(), heldX);
  EXPECT_TRUE(rig.device.connected());
}

TEST(Osc, FloodNeverMovesTheHandFasterThanTheSpeedClamp) {
  OscRig rig;
  ASSERT_TRUE(rig.opened);
  auto attacker = OscSocket::bindLoopback(0);
  ASSERT_TRUE(attacker.ok());
  OscEndpoint tako;
  tako.port = rig.device.port();
  // 4000 valid states whose positions jump across the whole ±0.9 m range each packet.
  constexpr int kFlood = 4000;
  for (int k = 1; k <= kFlood; ++k) {
    const float x = (k % 2 == 0) ? 0.9f : -0.9f;
    OscMessage m{osc::kStatePath, osc::kStateTypes,
                 {OscArg::int32(k), OscArg::float32(x), OscArg::float32(-x), OscArg::float32(x), OscArg::float32(0),
                  OscArg::float32(0), OscArg::float32(0), OscArg::int32(0), OscArg::float32(0)}};
    ASSERT_TRUE(attacker->send(tako, m).ok());
  }
  ASSERT_TRUE(rig.device.waitForInput(kWaitMs));
  const double maxStepM = identityServo().maxHandSpeedMps * kDtS;
  Vec3 previous = Vec3::Zero();
  bool hasPrevious = false;
  for (int k = 0; k < 100; ++k) {
    rig.servo.tick(k * kDtS);
    const Vec3 hand = rig.command().targetWorldM;
    if (hasPrevious) {
      ASSERT_LE((hand - previous).norm(), maxStepM + 1e-12) << "tick " << k;
    }
    previous = hand;
    hasPrevious = rig.device.connected();
  }
  const OscStats s = rig.device.stats();
  EXPECT_GT(s.floodTicks, 0u);
  EXPECT_LE(s.packets + s.floodDiscarded, static_cast<std::uint64_t>(kFlood));
  EXPECT_GT(s.accepted, 0u);
  // The per-tick budget held: at most 32 decoded per tick.
  EXPECT_LE(s.packets, 100u * 32u);
}

// Random bytes and randomly mutated valid messages: nothing crashes, every datagram
// is accounted for, and the hand never moves faster than the clamp.
TEST(Osc, FuzzedDatagramsAreAllAccountedFor) {
  OscRig rig;
  ASSERT_TRUE(rig.opened);
  auto attacker = OscSocket::bindLoopback(0);
  ASSERT_TRUE(attacker.ok());
  OscEndpoint tako;
  tako.port = rig.device.port();
  OscMessage valid{osc::kStatePath, osc::kStateTypes, {OscArg::int32(1)}};
  for (int k = 0; k < 6; ++k) valid.args.push_back(OscArg::float32(0.01f));
  valid.args.push_back(OscArg::int32(0));
  valid.args.push_back(OscArg::float32(0.0f));
  const auto validBytes = encodeOsc(valid);
  ASSERT_TRUE(validBytes.ok());
  Rng rng(4242);
  constexpr int kDatagrams = 3000;
  std::vector<std::uint8_t> bytes;
  const double maxStepM = identityServo().maxHandSpeedMps * kDtS;
  rig.servo.tick(0.0);  // the hand starts at the mapping's origin
  Vec3 previous = rig.command().targetWorldM;
  int ticks = 1;
  for (int k = 0; k < kDatagrams; ++k) {
    if (rng.uniform01() < 0.5) {
      bytes.resize(rng.below(80));
      for (auto& b : bytes) b = static_cast<std::uint8_t>(rng.below(256));
    } else {
      bytes = *validBytes;
      // Flip a few bytes anywhere: path, type tags, sizes or values.
      for (int flips = 1 + static_cast<int>(rng.below(3)); flips > 0; --flips) {
        bytes[rng.below(bytes.size())] ^= static_cast<std::uint8_t>(1u + rng.below(255));
      }
      if (rng.uniform01() < 0.2) bytes.resize(rng.below(bytes.size()));
    }
    if (bytes.empty()) bytes.push_back(0);
    ASSERT_TRUE(attacker->sendRaw(tako, bytes.data(), bytes.size()).ok());
    // One tick per datagram, so the per-tick budget never discards any.
    ASSERT_TRUE(rig.device.waitForInput(kWaitMs));
    rig.servo.tick(ticks++ * kDtS);
    const Vec3 hand = rig.command().targetWorldM;
    ASSERT_TRUE(allFinite(hand));
    ASSERT_LE((hand - previous).norm(), maxStepM + 1e-12);
    previous = hand;
  }
  const OscStats s = rig.device.stats();
  EXPECT_EQ(s.packets, static_cast<std::uint64_t>(kDatagrams));
  EXPECT_EQ(s.accepted + s.malformed + s.wrongTypes + s.unknownAddress + s.outOfRange + s.stale, s.packets);
  EXPECT_GT(s.malformed, 0u);
}

}  // namespace
}  // namespace tako::haptics
