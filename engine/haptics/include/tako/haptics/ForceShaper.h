#pragma once
/// haptics/ForceShaper: from the simulation's tension at the hand to the force the
/// flyer feels (MODEL.md §4.2: F = β_F · tension, along the string), with the safety
/// rules: clamp, ramp-in, first-order low-pass, NaN → zero, watchdog.

#include "tako/core/Math.h"
#include "tako/core/Result.h"
#include "tako/haptics/Exchange.h"

#include <cstdint>
#include <optional>

namespace tako::haptics {

/// Force shaping parameters.
struct ForceShapingDef {
  /// β_F: felt force per newton of string tension (dimensionless). 0.15 puts the
  /// prototype's 18.6 N steady tension (STACK.md) at 2.8 N, inside an Omni's 3.3 N.
  double betaF = 0.15;
  double maxForceN = 3.3;              ///< clamp on the force magnitude (N); the device's own maximum also applies
  double rampSlopeNps = 6.6;           ///< ramp-in: the force magnitude rises at most this fast (N/s) — 0 → 3.3 N in 0.5 s
  double lowPassTimeConstantS = 0.0008;///< first-order low-pass time constant τ (s): cut-off 1/(2πτ) ≈ 200 Hz
  double watchdogS = 0.010;            ///< zero the force when no new feedback arrived for this long (s)
};

/// Checks a ForceShapingDef (every value finite; β_F ≥ 0; the others > 0).
Status validate(const ForceShapingDef& def);

/// Why the shaper is sending zero, or not.
enum class ShaperState {
  Off,       ///< output disabled (device not connected, clutch held)
  NoFeedback,///< nothing received yet, or the watchdog tripped
  Fault,     ///< the latest feedback was not finite (NaN or infinity)
  Ramping,   ///< ramping in: magnitude rate-limited to rampSlopeNps
  Active,    ///< following β_F · tension
};

/// The shaping state machine, advanced once per servo tick. Not thread-safe.
class ForceShaper {
 public:
  /// `def` must pass validate().
  explicit ForceShaper(const ForceShapingDef& def);

  /// One tick at servo time nowS (s). `feedback` is the latest feedback (nullptr if
  /// none ever), `fresh` whether it is new since the previous tick, `enabled` whether
  /// output is allowed now. `deviceMaxForceN` is the device's own limit (N).
  /// Returns the force on the hand, world frame (N).
  Vec3 update(double nowS, const HandFeedback* feedback, bool fresh, bool enabled, double deviceMaxForceN);

  /// What the last update() did.
  ShaperState state() const { return m_state; }
  /// Times a non-finite feedback was seen.
  std::uint64_t nonFiniteCount() const { return m_nonFinite; }
  /// Times the watchdog zeroed the force.
  std::uint64_t watchdogTrips() const { return m_watchdogTrips; }
  /// The low-pass delay at low frequency for a given servo period (s): (1 − a)/a · dt with a = 1 − e^(−dt/τ).
  static double lowPassDelayS(double tauS, double periodS);
  /// The parameters it was built with.
  const ForceShapingDef& def() const { return m_def; }

 private:
  void zero(ShaperState state);
  ForceShapingDef m_def;
  ShaperState m_state = ShaperState::NoFeedback;
  Vec3 m_filteredN = Vec3::Zero();
  double m_lastMagnitudeN = 0.0;
  std::optional<double> m_lastFreshS;
  std::optional<double> m_rampStartS;
  std::optional<double> m_lastTickS;
  bool m_watchdogTripped = false;
  std::uint64_t m_nonFinite = 0;
  std::uint64_t m_watchdogTrips = 0;
};

/// The single guard right before a device write: a non-finite force becomes zero,
/// a force longer than maxForceN is scaled back to maxForceN (direction kept).
/// `clamped` / `nonFinite` report what happened.
Vec3 limitForDevice(const Vec3& forceN, double maxForceN, bool& clamped, bool& nonFinite);

}  // namespace tako::haptics
