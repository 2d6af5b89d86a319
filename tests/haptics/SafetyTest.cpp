#include "tako/haptics/ScriptedDevice.h"
#include "tako/haptics/ServoLoop.h"

#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tako::haptics {
namespace {

constexpr double kDtS = 0.001;  // the servo period the tests fake (1 kHz)
// Forces are products of a few doubles: 1e-9 N is far above rounding, far below any force that matters.
constexpr double kTolN = 1e-9;

ScriptDef still(std::uint32_t buttons = 0, double maxForceN = 3.3) {
  ScriptDef def;
  def.waypoints.push_back({0.0, Vec3::Zero(), buttons, 0.0});
  def.waypoints.push_back({1000.0, Vec3::Zero(), buttons, 0.0});
  def.limits.maxForceN = maxForceN;
  return def;
}

// The simulation's side of the exchange, as the game will run it: publish after each step.
struct FakeSim {
  HandExchange& exchange;
  std::uint64_t sequence = 0;
  void publish(double tensionN, const Vec3& direction = Vec3::UnitX()) {
    HandFeedback f;
    f.tensionN = tensionN;
    f.directionWorld = direction;
    f.sequence = ++sequence;
    exchange.publishFeedback(f);
  }
};

struct Rig {
  explicit Rig(ScriptDef script, ServoDef def = {}) : device(std::move(script)), sim{exchange}, servo(device, exchange, def) {
    EXPECT_TRUE(device.open().ok());
  }
  // Fake time is a tick count times the period, so it never drifts by rounding.
  double tick() {
    servo.tick(nowS);
    ++ticks;
    nowS = static_cast<double>(ticks) * kDtS;
    return device.lastForceN().norm();
  }
  std::uint64_t ticks = 0;
  ScriptedDevice device;
  HandExchange exchange;
  FakeSim sim;
  ServoLoop servo;
  double nowS = 0.0;
};

TEST(Safety, ForceIsClampedToOurMaximumAndTheDevices) {
  Rig rig(still());
  double f = 0.0;
  for (int i = 0; i < 2000; ++i) {
    rig.sim.publish(1000.0);  // β_F · 1000 N = 150 N asked for
    f = rig.tick();
    ASSERT_LE(f, 3.3);
  }
  EXPECT_NEAR(f, 3.3, kTolN);
  // Along the string: world +X is device −z in the default mapping.
  EXPECT_LT(rig.device.lastForceN().z(), 0.0);
  EXPECT_NEAR(rig.device.lastForceN().x(), 0.0, kTolN);

  Rig weak(still(0, 1.5));
  for (int i = 0; i < 2000; ++i) {
    weak.sim.publish(1000.0);
    f = weak.tick();
    ASSERT_LE(f, 1.5);
  }
  EXPECT_NEAR(f, 1.5, kTolN);
}

TEST(Safety, NaNTensionSendsZeroInTheSameTick) {
  Rig rig(still());
  for (int i = 0; i < 1000; ++i) {
    rig.sim.publish(10.0);
    rig.tick();
  }
  ASSERT_NEAR(rig.device.lastForceN().norm(), 1.5, 1e-6);  // settled at β_F · 10 N
  rig.sim.publish(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(rig.tick(), 0.0);
  EXPECT_EQ(rig.servo.stats().nonFiniteFeedback, 1u);
  // An infinite direction too.
  rig.sim.publish(10.0, Vec3(std::numeric_limits<double>::infinity(), 0, 0));
  EXPECT_EQ(rig.tick(), 0.0);
  // Recovery only through a new ramp: the first force is at most one ramp step.
  rig.sim.publish(10.0);
  EXPECT_LE(rig.tick(), 6.6 * kDtS + kTolN);
}

TEST(Safety, WatchdogZeroesWithinTenMillisecondsOfSilence) {
  Rig rig(still());
  for (int i = 0; i < 1000; ++i) {
    rig.sim.publish(10.0);
    rig.tick();
  }
  const double lastPublishS = rig.nowS - kDtS;  // the tick that saw the last feedback
  // The simulation stops; the force holds for less than 10 ms of fake time, then is zero.
  double firstZeroS = -1.0;
  for (int i = 0; i < 30; ++i) {
    const double t = rig.nowS;
    const double f = rig.tick();
    if (f == 0.0 && firstZeroS < 0.0) firstZeroS = t;
    if (firstZeroS >= 0.0) {
      EXPECT_EQ(f, 0.0);
    }
  }
  ASSERT_GE(firstZeroS, 0.0);
  EXPECT_LE(firstZeroS - lastPublishS, 0.010 + 1e-12);
  EXPECT_GE(firstZeroS - lastPublishS, 0.009 - 1e-12);  // it does hold through short hiccups
  EXPECT_EQ(rig.servo.stats().watchdogTrips, 1u);
}

TEST(Safety, RampInNeverExceedsItsSlope) {
  ServoDef def;
  const double slope = def.shaping.rampSlopeNps;
  Rig rig(still(), def);
  double previous = 0.0;
  double startS = -1.0;
  for (int i = 0; i < 1000; ++i) {
    rig.sim.publish(100.0);  // asks for 15 N: clamped, so the ramp is the only limit early on
    const double t = rig.nowS;
    const double f = rig.tick();
    if (startS < 0.0) startS = t;
    ASSERT_LE(f, slope * (t - startS) + kTolN) << "at " << t;
    ASSERT_LE(f - previous, slope * kDtS + kTolN) << "at " << t;
    previous = f;
  }
  EXPECT_NEAR(previous, 3.3, kTolN);  // 3.3 N / 6.6 N/s = 0.5 s, well inside 1 s
}

TEST(Safety, ClutchZeroesAndRampsInAgain) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({1.0, Vec3::Zero(), kButtonClutch, 0.0});  // clutch from 1.0 s
  script.waypoints.push_back({1.1, Vec3::Zero(), 0, 0.0});              // released at 1.1 s
  script.waypoints.push_back({100.0, Vec3::Zero(), 0, 0.0});
  Rig rig(script);
  double previous = 0.0;
  double releaseS = -1.0;
  for (int i = 0; i < 2000; ++i) {
    rig.sim.publish(100.0);
    const double t = rig.nowS;
    const double f = rig.tick();
    const bool clutched = t >= 1.0 && t < 1.1;
    if (clutched) {
      EXPECT_EQ(f, 0.0);
    }
    if (t >= 1.1 && releaseS < 0.0) releaseS = t;
    if (releaseS >= 0.0) {
      ASSERT_LE(f, 6.6 * (t - releaseS) + kTolN);
      ASSERT_LE(f - previous, 6.6 * kDtS + kTolN);
    }
    previous = f;
  }
  EXPECT_NEAR(previous, 3.3, kTolN);
}

TEST(Safety, LowPassFollowsItsStatedTimeConstant) {
  Rig rig(still());
  for (int i = 0; i < 1000; ++i) {
    rig.sim.publish(10.0);
    rig.tick();
  }
  const double before = rig.device.lastForceN().norm();
  ASSERT_NEAR(before, 1.5, 1e-9);
  // A step of 1.5 N (10 → 20 N): y_k = 3.0 − 1.5 e^(−k dt/τ), exactly, for a first-order low-pass.
  const double tau = ServoDef{}.shaping.lowPassTimeConstantS;
  for (int k = 1; k <= 5; ++k) {
    rig.sim.publish(20.0);
    const double f = rig.tick();
    EXPECT_NEAR(f, 3.0 - 1.5 * std::exp(-k * kDtS / tau), 1e-9) << "tick " << k;
  }
  // The stated delay at 1 kHz: (1 − a)/a · dt with a = 1 − e^(−1/0.8) = 0.7135 → 0.4016 ms.
  EXPECT_NEAR(ForceShaper::lowPassDelayS(tau, kDtS), 0.0004016, 0.0000001);
}

TEST(Safety, DeviceGuardReplacesNonFiniteAndScalesOverLimit) {
  bool clamped = false;
  bool nonFinite = false;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(limitForDevice(Vec3(nan, 0, 0), 3.3, clamped, nonFinite), Vec3::Zero());
  EXPECT_TRUE(nonFinite);
  EXPECT_EQ(limitForDevice(Vec3(0, -inf, 0), 3.3, clamped, nonFinite), Vec3::Zero());
  EXPECT_TRUE(nonFinite);
  const Vec3 big = limitForDevice(Vec3(1e300, 1e300, -1e300), 3.3, clamped, nonFinite);
  EXPECT_TRUE(clamped);
  EXPECT_LE(big.norm(), 3.3);
  EXPECT_NEAR(big.norm(), 3.3, 1e-9);
  EXPECT_TRUE(big.normalized().isApprox(Vec3(1, 1, -1).normalized(), 1e-12));  // direction kept
  const Vec3 fine = limitForDevice(Vec3(1, 2, 0.5), 3.3, clamped, nonFinite);
  EXPECT_FALSE(clamped);
  EXPECT_FALSE(nonFinite);
  EXPECT_EQ(fine, Vec3(1, 2, 0.5));
}

// A device that checks every force it is sent, over a random mix of good and
// hostile feedback, clutching and unplugging.
TEST(Safety, NoInputEverGetsANonFiniteOrOverLimitForceToTheDevice) {
  ScriptDef script;
  Rng rng(99);
  for (int k = 0; k < 200; ++k) {
    const std::uint32_t buttons = rng.uniform01() < 0.03 ? kButtonClutch : 0u;
    script.waypoints.push_back({0.05 * k, Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)), buttons, 0.0});
  }
  script.limits.maxForceN = 2.5;
  Rig rig(script);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double hostile[] = {nan, inf, -inf, 1e308, -1e308, -50.0, 0.0, 1e-300, 40.0, 10.0};
  double worstN = 0.0;
  int silentTicks = 0;
  for (int i = 0; i < 10000; ++i) {
    const double r = rng.uniform01();
    if (silentTicks > 0) {
      --silentTicks;  // the simulation has stalled: the watchdog trips after 10 ms
    } else if (r < 0.004) {
      const double t = hostile[rng.below(10)];
      const Vec3 d(hostile[rng.below(10)], rng.uniform(-1, 1), hostile[rng.below(10)]);
      rig.sim.publish(t, d);
    } else if (r < 0.006) {
      silentTicks = 15;
    } else {
      rig.sim.publish(rng.uniform(0.0, 60.0), Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
    }
    rig.tick();
    const Vec3 sent = rig.device.lastForceN();
    ASSERT_TRUE(allFinite(sent)) << "tick " << i;
    ASSERT_LE(sent.norm(), 2.5) << "tick " << i;
    worstN = std::max(worstN, sent.norm());
  }
  EXPECT_GT(rig.servo.stats().watchdogTrips, 0u);
  EXPECT_GT(rig.servo.stats().nonFiniteFeedback, 0u);
  EXPECT_GT(worstN, 2.0);  // the run did reach the limit, so the bound was exercised
  EXPECT_EQ(rig.servo.stats().nonFiniteForces, 0u);  // the shaper already zeroes every bad input itself
}

}  // namespace
}  // namespace tako::haptics
