#include "TestServo.h"

#include "tako/haptics/ControllerDevice.h"
#include "tako/haptics/ServoLoop.h"

#include <SDL.h>
#include "support/VirtualController.h"
#include <gtest/gtest.h>

#include <vector>

namespace tako::haptics {
namespace {

constexpr double kDtS = 0.001;

// Rumble requests that reached the (virtual) controller.
struct RumbleLog {
  std::vector<Uint16> low;
  std::vector<Uint16> high;
};

int SDLCALL onRumble(void* userdata, Uint16 low, Uint16 high) {
  auto* log = static_cast<RumbleLog*>(userdata);
  log->low.push_back(low);
  log->high.push_back(high);
  return 0;
}

// A virtual game controller attached through SDL's own virtual joystick driver (STACK.md).
class VirtualPad {
 public:
  explicit VirtualPad(RumbleLog& log) {
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    ok = SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) == 0;
    SDL_VirtualJoystickDesc desc = tako::test::virtualGameControllerDesc();
    desc.axis_mask = (1u << SDL_CONTROLLER_AXIS_MAX) - 1u;
    desc.button_mask = (1u << SDL_CONTROLLER_BUTTON_MAX) - 1u;
    desc.name = "Tako test pad";
    desc.userdata = &log;
    desc.Rumble = onRumble;
    index = SDL_JoystickAttachVirtualEx(&desc);
    ok = ok && index >= 0;
    joystick = ok ? SDL_JoystickOpen(index) : nullptr;
    ok = ok && joystick != nullptr;
    if (ok) {
      axis(SDL_CONTROLLER_AXIS_TRIGGERLEFT, -32768);
      axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, -32768);
    }
  }
  ~VirtualPad() {
    if (joystick != nullptr) SDL_JoystickClose(joystick);
    if (index >= 0 && attached) SDL_JoystickDetachVirtual(index);
    SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
  }
  void axis(SDL_GameControllerAxis a, Sint16 v) { SDL_JoystickSetVirtualAxis(joystick, a, v); }
  void button(SDL_GameControllerButton b, bool down) { SDL_JoystickSetVirtualButton(joystick, b, down ? 1 : 0); }
  void unplug() {
    SDL_JoystickClose(joystick);
    joystick = nullptr;
    SDL_JoystickDetachVirtual(index);
    attached = false;
  }
  bool ok = false;
  int index = -1;
  bool attached = true;
  SDL_Joystick* joystick = nullptr;
};

using test::identityServo;

TEST(Controller, SticksMoveTheHandTriggersReelAndRumbleGrowsWithTension) {
  RumbleLog log;
  VirtualPad pad(log);
  ASSERT_TRUE(pad.ok) << SDL_GetError();
  ControllerDevice device;
  ASSERT_TRUE(device.open().ok());
  EXPECT_TRUE(device.connected());
  HandExchange exchange;
  ServoLoop servo(device, exchange, identityServo());
  HandCommand command;

  // Full right on the left stick for 0.2 s: 0.3 m/s × 0.2 s = 0.06 m of device travel, ×10 = 0.6 m of hand.
  pad.axis(SDL_CONTROLLER_AXIS_LEFTX, 32767);
  int k = 0;
  for (; k <= 200; ++k) servo.tick(k * kDtS);
  exchange.latestCommand(command);
  // Rate control integrates 200 steps of 1 ms exactly; 1e-9 m is rounding.
  EXPECT_NEAR(command.targetWorldM.x(), 0.6, 1e-9);
  EXPECT_NEAR(command.targetWorldM.z(), 0.0, 1e-12);
  // Stick released (inside the deadzone): the hand stays.
  pad.axis(SDL_CONTROLLER_AXIS_LEFTX, 1000);
  pad.axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 32767);
  for (; k <= 300; ++k) servo.tick(k * kDtS);
  exchange.latestCommand(command);
  EXPECT_NEAR(command.targetWorldM.x(), 0.6, 1e-9);
  EXPECT_NEAR(command.reelRateMps, 2.0, 1e-12);  // right trigger pays out at the full reel rate
  pad.axis(SDL_CONTROLLER_AXIS_TRIGGERRIGHT, -32768);  // a released trigger is the raw axis minimum
  pad.axis(SDL_CONTROLLER_AXIS_TRIGGERLEFT, 32767);
  servo.tick(k++ * kDtS);
  exchange.latestCommand(command);
  EXPECT_NEAR(command.reelRateMps, -2.0, 1e-12);

  // Tension steps 4 → 8 → 16 N (β_F = 0.15: 0.6, 1.2, 2.4 N): each held 1 s, past the ramp-in.
  std::vector<Uint16> settled;
  std::uint64_t sequence = 0;
  for (double tension : {4.0, 8.0, 16.0}) {
    for (int i = 0; i < 1000; ++i, ++k) {
      HandFeedback f;
      f.tensionN = tension;
      f.directionWorld = Vec3::UnitX();
      f.sequence = ++sequence;
      exchange.publishFeedback(f);
      servo.tick(k * kDtS);
    }
    ASSERT_FALSE(log.low.empty());
    settled.push_back(log.low.back());
  }
  ASSERT_EQ(settled.size(), 3u);
  EXPECT_LT(settled[0], settled[1]);
  EXPECT_LT(settled[1], settled[2]);
  // Level = |F| / 3.3 N; 2.4 N → 0.727 of full scale (±1/256 from the resend threshold).
  EXPECT_NEAR(settled[2] / 65535.0, 2.4 / 3.3, 1.0 / 256.0 + 1e-6);
  EXPECT_NEAR(device.rumbleLevel(), 2.4 / 3.3, 1.0 / 256.0 + 1e-6);
  EXPECT_GT(log.high.back(), 0);

  // Unplugged: reported at the next read, and the force goes to zero.
  pad.unplug();
  servo.tick(k++ * kDtS);
  EXPECT_FALSE(device.connected());
  ServoReport report;
  ASSERT_TRUE(servo.latestReport(report));
  EXPECT_EQ(report.forceDeviceN, Vec3::Zero());
  device.close();
}

TEST(Controller, NoControllerIsAnErrorNotACrash) {
  ControllerDef def;
  def.joystickIndex = 42;
  ControllerDevice device(def);
  EXPECT_FALSE(device.open().ok());
  EXPECT_FALSE(device.connected());
  EXPECT_FALSE(device.read(0.0).valid);
}

}  // namespace
}  // namespace tako::haptics
