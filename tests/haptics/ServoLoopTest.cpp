#include "TestServo.h"

#include "tako/haptics/ScriptedDevice.h"
#include "tako/haptics/ServoLoop.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace tako::haptics {
namespace {

constexpr double kDtS = 0.001;
constexpr double kTolM = 1e-9;  // sums of a few thousand exact-ish doubles

using test::identityServo;

TEST(ServoLoop, HandTargetFollowsTheDeviceAndIsPublished) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({1.0, Vec3(0.05, 0.0, 0.0), 0, 0.5});  // 0.05 m/s device = 0.5 m/s hand
  ScriptedDevice device(script);
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, identityServo());
  HandCommand command;
  for (int i = 0; i <= 500; ++i) servo.tick(i * kDtS);
  ASSERT_TRUE(exchange.latestCommand(command));
  EXPECT_EQ(command.sequence, 501u);
  EXPECT_NEAR(command.timeS, 0.5, 1e-12);
  EXPECT_NEAR(command.targetWorldM.x(), 0.25, kTolM);  // 10 × 0.025 m
  EXPECT_NEAR(command.targetWorldM.y(), 1.0, kTolM);
  EXPECT_NEAR(command.velocityWorldMps.x(), 0.5, 1e-6);
  EXPECT_EQ(command.reelRateMps, 0.0);
  EXPECT_EQ(servo.stats().speedClamps, 0u);
}

TEST(ServoLoop, SpeedClampLimitsJumps) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.0101, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.0102, Vec3(0.1, 0, 0), 0, 0.0});  // a 1 m hand jump in 0.1 ms
  script.waypoints.push_back({10.0, Vec3(0.1, 0, 0), 0, 0.0});
  ScriptedDevice device(script);
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoDef def = identityServo();
  def.maxHandSpeedMps = 5.0;
  ServoLoop servo(device, exchange, def);
  HandCommand command;
  double previousX = 0.0;
  for (int i = 0; i < 400; ++i) {
    servo.tick(i * kDtS);
    exchange.latestCommand(command);
    ASSERT_LE(command.targetWorldM.x() - previousX, 5.0 * kDtS + kTolM);
    ASSERT_LE(command.velocityWorldMps.norm(), 5.0 + 1e-9);
    previousX = command.targetWorldM.x();
  }
  EXPECT_NEAR(command.targetWorldM.x(), 1.0, kTolM);  // it gets there, 0.2 s later
  EXPECT_GT(servo.stats().speedClamps, 150u);
}

TEST(ServoLoop, UnpluggedDeviceHoldsTheHandAndGetsNoForce) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.5, Vec3(0.02, 0, 0), 0, 0.0});  // ends (unplugs) after 0.5 s
  ScriptedDevice device(script);
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, identityServo());
  HandFeedback f;
  f.directionWorld = Vec3::UnitX();
  f.tensionN = 10.0;
  HandCommand command;
  for (int i = 0; i < 1000; ++i) {
    f.sequence = static_cast<std::uint64_t>(i + 1);
    exchange.publishFeedback(f);
    servo.tick(i * kDtS);
    if (i == 400) {
      EXPECT_GT(device.lastForceN().norm(), 1.0);
    }
  }
  EXPECT_FALSE(device.connected());
  EXPECT_EQ(device.lastForceN(), Vec3::Zero());
  exchange.latestCommand(command);
  EXPECT_NEAR(command.targetWorldM.x(), 0.2, kTolM);
}

TEST(ServoLoop, TensionReachesTheForceInTheNextTick) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({100.0, Vec3::Zero(), 0, 0.0});
  ScriptedDevice device(script);
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, identityServo());
  HandFeedback f;
  f.directionWorld = Vec3::UnitY();
  f.tensionN = 5.0;
  int i = 0;
  for (; i < 1000; ++i) {
    f.sequence = static_cast<std::uint64_t>(i + 1);
    exchange.publishFeedback(f);
    servo.tick(i * kDtS);
  }
  const double before = device.lastForceN().y();
  f.tensionN = 15.0;
  f.sequence = static_cast<std::uint64_t>(i + 1);
  exchange.publishFeedback(f);
  servo.tick(i * kDtS);
  // One tick later the force has moved by a = 1 − e^(−dt/τ) of the 1.5 N step.
  EXPECT_NEAR(device.lastForceN().y() - before, 1.5 * (1.0 - std::exp(-kDtS / 0.0008)), 1e-9);
  ServoReport report;
  ASSERT_TRUE(servo.latestReport(report));
  EXPECT_EQ(report.feedbackSequence, f.sequence);
}

TEST(ServoLoop, ThreadRunnerTicksAndStopsWithZeroForce) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.loop = true;
  script.waypoints.push_back({1.0, Vec3(0.01, 0, 0), 0, 0.0});
  ScriptedDevice device(script);
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, identityServo());
  ASSERT_TRUE(servo.start().ok());
  EXPECT_FALSE(servo.start().ok());
  // Waits for progress, not for a time: the bound only stops a hung test.
  HandFeedback f;
  f.directionWorld = Vec3::UnitX();
  f.tensionN = 10.0;
  for (int i = 0; i < 5000 && servo.stats().ticks < 50; ++i) {
    f.sequence = static_cast<std::uint64_t>(i + 1);
    exchange.publishFeedback(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  servo.stop();
  EXPECT_FALSE(servo.running());
  EXPECT_GE(servo.stats().ticks, 50u);
  EXPECT_EQ(device.lastForceN(), Vec3::Zero());
  HandCommand command;
  EXPECT_TRUE(exchange.latestCommand(command));
  EXPECT_GE(command.sequence, 50u);
}

}  // namespace
}  // namespace tako::haptics
