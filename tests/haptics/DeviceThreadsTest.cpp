// A device's connected() asked from another thread while its servo loop runs, as the
// game asks it every frame (game/Game.cpp checkDevice and checkHumanDevices: an
// unplugged device hands the line to the mouse, or holds a player's kite). read() on the
// servo thread updates what connected() returns, so that state must be safe to read
// across threads. Under `./tako test --tsan` an unsynchronised flag is a ThreadSanitizer
// report, which fails the test (halt_on_error); in the other builds the tests check
// that the other thread sees the device come and go.
#include "TestServo.h"

#include "HapticSim.h"

#include "tako/haptics/OscDevice.h"
#include "tako/haptics/ScriptedDevice.h"
#include "tako/haptics/ServoLoop.h"

#include "support/WaitFor.h"
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace tako::haptics {
namespace {

using tako::test::waitFor;

// A script that ends: the device reports unplugged once its servo time passes 50 ms.
TEST(DeviceThreads, AScriptThatEndsIsSeenUnpluggedFromAnotherThread) {
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({0.05, Vec3(0.01, 0.0, 0.0), 0, 0.0});
  ScriptedDevice device(script);
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, test::identityServo());
  ASSERT_TRUE(servo.start().ok());
  EXPECT_TRUE(waitFor([&] { return !device.connected(); })) << "the script's end reaches the other thread";
  servo.stop();
}

// A bridge over OSC says hello and streams its state; the other thread sees the device
// connect. Then the bridge falls silent and the device is seen unplugged (after the
// silence timeout, 0.1 s by default).
TEST(DeviceThreads, AnOscBridgeComingAndGoingIsSeenFromAnotherThread) {
  OscDevice device;
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, test::identityServo());
  hapticsim::HapticSimDef simDef;
  simDef.takoPort = device.port();
  simDef.mode = hapticsim::Mode::Script;
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({1.0, Vec3(0.02, 0.0, 0.0), 0, 0.0});
  script.loop = true;
  simDef.script = script;
  auto bridge = hapticsim::HapticSim::create(simDef);
  ASSERT_TRUE(bridge.ok()) << bridge.error().describe();
  ASSERT_TRUE(servo.start().ok());
  ASSERT_TRUE(bridge->sendHello().ok());
  double bridgeTimeS = 0.0;
  EXPECT_TRUE(waitFor([&] {
    // The bridge streams at about 1 kHz (the waits' 1 ms) while this thread watches.
    EXPECT_TRUE(bridge->step(bridgeTimeS, 0.001).ok());
    bridgeTimeS += 0.001;
    return device.connected();
  })) << "the bridge's state reaches the servo thread and connected() says so here";
  EXPECT_TRUE(waitFor([&] { return !device.connected(); })) << "a silent bridge is seen unplugged";
  servo.stop();
}

}  // namespace
}  // namespace tako::haptics
