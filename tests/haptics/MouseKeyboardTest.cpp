#include "TestServo.h"

#include "tako/haptics/MouseKeyboardDevice.h"
#include "tako/haptics/ServoLoop.h"

#include <gtest/gtest.h>

namespace tako::haptics {
namespace {

constexpr double kDtS = 0.001;

using test::identityServo;

TEST(MouseKeyboard, DragMovesTheHandAndTheTensionIsShown) {
  MouseKeyboardDevice device;
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoLoop servo(device, exchange, identityServo());
  HandCommand command;
  int k = 0;
  servo.tick(k++ * kDtS);

  // Moving without the button does nothing.
  device.mouseMotion(100.0, 0.0);
  servo.tick(k++ * kDtS);
  exchange.latestCommand(command);
  EXPECT_NEAR(command.targetWorldM.x(), 0.0, 1e-12);

  // Dragging 100 px right and 50 px up: 0.02 m and 0.01 m of device, ×10 for the hand.
  device.dragButton(true);
  device.mouseMotion(100.0, -50.0);
  device.dragButton(false);
  for (int i = 0; i < 200; ++i) servo.tick(k++ * kDtS);  // the speed clamp lets 0.22 m through in 22 ms
  exchange.latestCommand(command);
  EXPECT_NEAR(command.targetWorldM.x(), 0.2, 1e-9);
  EXPECT_NEAR(command.targetWorldM.y(), 1.1, 1e-9);
  // Wheel away from the user: device −z.
  device.mouseWheel(2.0);
  device.reelKeys(false, true);
  for (int i = 0; i < 50; ++i) servo.tick(k++ * kDtS);
  exchange.latestCommand(command);
  EXPECT_NEAR(command.targetWorldM.z(), -0.1, 1e-9);
  EXPECT_EQ(command.reelRateMps, -1.5);

  // The tension is shown as the force a device would render: β_F · 10 N = 1.5 N.
  for (int i = 0; i < 1000; ++i) {
    HandFeedback f;
    f.tensionN = 10.0;
    f.directionWorld = Vec3::UnitX();
    f.sequence = static_cast<std::uint64_t>(i + 1);
    exchange.publishFeedback(f);
    servo.tick(k++ * kDtS);
  }
  Vec3 shown;
  EXPECT_TRUE(device.shownForce(shown));
  EXPECT_NEAR(shown.x(), 1.5, 1e-9);
}

TEST(MouseKeyboard, TheWorkspaceBoundsADrag) {
  MouseKeyboardDevice device;
  ASSERT_TRUE(device.open().ok());
  device.dragButton(true);
  device.mouseMotion(1e6, 0.0);
  const DeviceSample s = device.read(0.0);
  EXPECT_NEAR(s.positionM.norm(), 0.10, 1e-12);
}

}  // namespace
}  // namespace tako::haptics
