#pragma once
/// haptics/ControllerDevice: a game controller through SDL2 as a hand device.
/// Rate control: the sticks set the device-frame velocity (left stick: x right and
/// z toward the user; right stick vertical: y up), integrated into a position held
/// inside the workspace sphere. Triggers reel (right pays out, left reels in). The
/// force cannot be felt as a force: its size drives rumble, and an SDL haptic
/// constant-force effect where the controller has one. Initialises only the SDL
/// game-controller and haptic subsystems (no video), so it works headless.

#include "tako/haptics/Device.h"

#include <atomic>
#include <cstdint>
#include <string>

struct _SDL_GameController;
struct _SDL_Haptic;

namespace tako::haptics {

/// Settings of the controller backend (device frame, like an Omni: x right, y up, z toward the user).
struct ControllerDef {
  int joystickIndex = -1;           ///< SDL joystick index to open; −1 = the first game controller
  double fullStickSpeedMps = 0.3;   ///< device-frame speed at full stick (m/s); ×mapping scale for the hand
  double deadzone = 0.15;           ///< fraction of stick travel ignored around the centre (0–1)
  double workspaceRadiusM = 0.10;   ///< the integrated position stays inside this sphere (m)
  double maxReelRateMps = 2.0;      ///< reel rate at a fully pressed trigger (m/s)
  double maxForceN = 3.3;           ///< the force range reported to the servo loop (N)
  double rumbleFullScaleN = 3.3;    ///< force at which rumble is full strength (N)
  double rumbleRefreshS = 0.05;     ///< rumble is re-sent at least this often (s) and lasts twice this
};

class ControllerDevice final : public Device {
 public:
  /// A closed device; open() finds the controller.
  explicit ControllerDevice(const ControllerDef& def = {});
  ~ControllerDevice() override;
  ControllerDevice(const ControllerDevice&) = delete;
  ControllerDevice& operator=(const ControllerDevice&) = delete;

  /// Initialises SDL's game-controller subsystem (and haptics if available) and opens the controller.
  Status open() override;
  void close() override;
  bool connected() const override { return m_connected; }
  DeviceLimits limits() const override;
  DeviceSample read(double nowS) override;
  /// Turns the force into rumble (and a constant-force effect when present).
  void writeForce(const Vec3& forceDeviceN, double nowS) override;
  std::string name() const override { return m_name; }

  /// The rumble strength last requested, 0–1.
  double rumbleLevel() const { return m_rumbleLevel; }
  /// True when the controller has an SDL constant-force haptic effect in use.
  bool hasConstantForce() const { return m_effect >= 0; }

 private:
  double stick(int axis) const;
  ControllerDef m_def;
  _SDL_GameController* m_controller = nullptr;
  _SDL_Haptic* m_haptic = nullptr;
  int m_effect = -1;
  bool m_sdlController = false;
  bool m_sdlHaptic = false;
  std::atomic<bool> m_connected{false};  // written by read() (servo thread), read by connected() from any thread
  std::string m_name = "controller";
  Vec3 m_positionM = Vec3::Zero();
  Vec3 m_velocityMps = Vec3::Zero();
  double m_lastReadS = 0.0;
  bool m_hasRead = false;
  double m_rumbleLevel = 0.0;
  double m_lastRumbleS = -1e9;
  double m_lastEffectS = -1e9;
};

}  // namespace tako::haptics
