#pragma once
/// haptics/ScriptedDevice: a device that plays a scripted motion (waypoints in
/// time, linearly interpolated) and keeps the forces it is sent. For regression
/// runs, demos and tools/haptic-sim; read from a JSON file or built in code.

#include "tako/core/Math.h"
#include "tako/core/Result.h"
#include "tako/haptics/Device.h"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tako::haptics {

/// One point of a script. Fields match the file's: t_s, position_m, buttons, reel_rate_mps.
struct ScriptWaypoint {
  double timeS = 0.0;              ///< time since the script started (s)
  Vec3 positionM = Vec3::Zero();   ///< device position, device frame (m)
  std::uint32_t buttons = 0;       ///< Button bits held from this waypoint until the next
  double reelRateMps = 0.0;        ///< reel rate held from this waypoint until the next (m/s)
};

/// A script: waypoints in increasing time, plus the device limits to report.
struct ScriptDef {
  std::vector<ScriptWaypoint> waypoints;  ///< at least one, strictly increasing t_s
  DeviceLimits limits;                    ///< what the scripted device reports
  bool loop = false;                      ///< start again after the last waypoint
};

/// Checks a ScriptDef (non-empty, increasing times, finite values).
Status validate(const ScriptDef& def);
/// Reads a script file: { "waypoints": [{ "t_s", "position_m", "buttons", "reel_rate_mps" }], "loop", "limits": {...} }.
Result<ScriptDef> readScript(const std::filesystem::path& path);
/// The same from JSON text (`label` names it in errors).
Result<ScriptDef> readScriptText(const std::string& text, const std::string& label);

/// The motion of a script as a function of time.
class ScriptedMotion {
 public:
  /// `def` must pass validate().
  explicit ScriptedMotion(ScriptDef def);
  /// The device sample at script time tS (s): position interpolated, velocity the
  /// segment's slope, buttons and reel of the waypoint at or before tS.
  DeviceSample sample(double tS) const;
  /// Time of the last waypoint (s).
  double durationS() const { return m_def.waypoints.back().timeS; }
  /// The script.
  const ScriptDef& def() const { return m_def; }

 private:
  ScriptDef m_def;
};

/// A Device that plays a ScriptedMotion. Script time is servo time minus the
/// time of the first read. It reports unplugged after the script ends (unless it loops).
class ScriptedDevice final : public Device {
 public:
  /// `def` must pass validate().
  explicit ScriptedDevice(ScriptDef def);
  Status open() override;
  void close() override;
  bool connected() const override { return m_open && !m_ended; }
  DeviceLimits limits() const override { return m_motion.def().limits; }
  DeviceSample read(double nowS) override;
  void writeForce(const Vec3& forceDeviceN, double nowS) override;
  std::string name() const override { return "script"; }

  /// The last force written, device frame (N).
  const Vec3& lastForceN() const { return m_lastForceN; }
  /// How many forces were written.
  std::uint64_t forcesWritten() const { return m_forcesWritten; }

 private:
  ScriptedMotion m_motion;
  bool m_open = false;
  std::atomic<bool> m_ended{false};  // written by read() (servo thread), read by connected() from any thread
  bool m_started = false;
  double m_startS = 0.0;
  Vec3 m_lastForceN = Vec3::Zero();
  std::uint64_t m_forcesWritten = 0;
};

}  // namespace tako::haptics
