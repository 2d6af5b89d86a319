#pragma once
/// haptics/MouseKeyboardDevice: the mouse and keyboard as a hand device. The game's
/// event loop feeds it (dragging moves the hand; the wheel moves it toward or away;
/// keys reel and clutch); the tension is shown on screen, not felt. The event loop
/// and the servo thread meet through triple buffers, so neither ever waits.

#include "tako/haptics/Device.h"
#include "tako/haptics/Exchange.h"

namespace tako::haptics {

/// Settings (device frame: x right, y up, z toward the user, like an Omni).
struct MouseKeyboardDef {
  double metresPerPixel = 0.0002;      ///< device travel per pixel dragged (m/px): 500 px = 0.1 m
  double metresPerWheelClick = 0.005;  ///< device travel along z per wheel click (m)
  double workspaceRadiusM = 0.10;      ///< the position stays inside this sphere (m)
  double reelRateMps = 1.5;            ///< reel rate while a reel key is held (m/s)
  double maxForceN = 3.3;              ///< the force range shown (N), as an Omni would feel it
};

class MouseKeyboardDevice final : public Device {
 public:
  /// A closed device at the workspace centre.
  explicit MouseKeyboardDevice(const MouseKeyboardDef& def = {});

  // ---- the game's event loop (one thread) ----
  /// The drag button went down or up; the hand moves only while it is down.
  void dragButton(bool down);
  /// The mouse moved by (dx, dy) pixels, screen axes (y down).
  void mouseMotion(double dxPx, double dyPx);
  /// The wheel turned; + is away from the user (device −z).
  void mouseWheel(double clicks);
  /// Reel keys held: pay out, reel in (both or neither: no reeling).
  void reelKeys(bool payOut, bool reelIn);
  /// The clutch key (hold to re-centre) and the primary action key.
  void clutchKey(bool down);
  /// The primary action key (Button kButtonPrimary).
  void primaryKey(bool down);
  /// The force to show, device frame (N); returns true when it changed since the last call.
  bool shownForce(Vec3& forceDeviceN) { return m_shown.read(forceDeviceN); }

  // ---- Device (the servo thread) ----
  Status open() override;
  void close() override { m_open = false; }
  bool connected() const override { return m_open; }
  DeviceLimits limits() const override;
  DeviceSample read(double nowS) override;
  /// Nothing is felt: the force is passed to shownForce().
  void writeForce(const Vec3& forceDeviceN, double /*nowS*/) override { m_shown.write(forceDeviceN); }
  std::string name() const override { return "mouse+keyboard"; }

 private:
  struct Input {
    Vec3 positionM = Vec3::Zero();
    std::uint32_t buttons = 0;
    double reelRateMps = 0.0;
  };
  void publish() { m_inputs.write(m_input); }
  void setButton(std::uint32_t bit, bool down);

  MouseKeyboardDef m_def;
  Input m_input;           // event-loop side
  bool m_dragging = false; // event-loop side
  TripleBuffer<Input> m_inputs;
  TripleBuffer<Vec3> m_shown;
  bool m_open = false;
  Input m_latest;          // servo side
  Vec3 m_lastPositionM = Vec3::Zero();
  double m_lastReadS = 0.0;
  bool m_hasRead = false;
};

}  // namespace tako::haptics
