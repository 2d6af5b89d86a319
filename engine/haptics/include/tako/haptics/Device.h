#pragma once
/// haptics/Device: the one interface every input device implements (OSC bridge,
/// game controller, mouse and keyboard, script, replay). Positions, velocities and
/// forces are in the device's own frame; the servo loop maps them to the world.

#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <string>

namespace tako::haptics {

/// Button bits shared by every backend (HandCommand::buttons, DeviceSample::buttons).
enum Button : std::uint32_t {
  kButtonClutch = 1u << 0,     ///< held: the hand stays still while the device moves (re-centring)
  kButtonPrimary = 1u << 1,    ///< the device's main button (game use)
  kButtonSecondary = 1u << 2,  ///< the second button (game use)
};

/// What a device can do. Defaults: an Omni-class device (CHAI3D's device table, MODEL.md).
struct DeviceLimits {
  double workspaceRadiusM = 0.10;  ///< radius of the reachable workspace around the device origin (m)
  double maxForceN = 3.3;          ///< largest force it may be sent (N)
  double stiffnessNpm = 700.0;     ///< nominal stiffness it can render stably (N/m)
};

/// One reading of the device.
struct DeviceSample {
  Vec3 positionM = Vec3::Zero();    ///< end-effector position, device frame (m)
  Vec3 velocityMps = Vec3::Zero();  ///< end-effector velocity, device frame (m/s)
  std::uint32_t buttons = 0;        ///< Button bits
  double reelRateMps = 0.0;         ///< requested reel rate (m/s); + pays out, − reels in
  bool valid = false;               ///< false when the device has produced no reading yet
};

/// A force-feedback or input device. open() and close() are called by the owner
/// while no servo loop runs; read() and writeForce() only from the servo thread (the
/// thread that calls ServoLoop::tick). connected() may be called from any thread while
/// the servo loop runs (the game polls it each frame to notice an unplugged device), so
/// what read() changes of its answer is atomic.
class Device {
 public:
  virtual ~Device() = default;
  /// Opens the device; an error says why it cannot be used.
  virtual Status open() = 0;
  /// Closes it (idempotent); a closed device is not connected.
  virtual void close() = 0;
  /// False when the device is unplugged, closed, or its stream has ended or gone silent.
  virtual bool connected() const = 0;
  /// The device's limits (the servo loop never exceeds maxForceN).
  virtual DeviceLimits limits() const = 0;
  /// Reads the device at servo time nowS (s).
  virtual DeviceSample read(double nowS) = 0;
  /// Sends a force, device frame (N). The servo loop guarantees it is finite and
  /// no larger than limits().maxForceN.
  virtual void writeForce(const Vec3& forceDeviceN, double nowS) = 0;
  /// A short name for logs and the UI.
  virtual std::string name() const = 0;
};

}  // namespace tako::haptics
