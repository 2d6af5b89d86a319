#pragma once
/// aero/Trim: the quasi-static flight of a kite on a straight, massless line in a
/// steady uniform wind along world +X, in the vertical x–y plane. The kite's span
/// lies along world +Z; its attitude is set by α, the angle between the wind and the
/// sail, with the top edge upwind. Gravity acts at the CG, the line pulls at the
/// bridle, tails are left out. Flight tests use it as the reference equilibrium.

#include "tako/aero/KiteAero.h"

#include "tako/core/Math.h"
#include "tako/core/Result.h"

namespace tako::aero {

/// The steady conditions of a trim.
struct TrimConditions {
  double windSpeedMps = 6.0;     ///< wind along world +X (m/s)
  double airDensityKgM3 = 1.21;  ///< (kg/m³), the original's value
  double gravityMps2 = 9.8;      ///< (m/s²), along world −Y
  double areaFactor = 1.0;       ///< S / S_init (–)
};

/// A trimmed kite.
struct TrimResult {
  double alphaRad = 0.0;                ///< angle of attack at trim (rad)
  double tensionN = 0.0;                ///< line tension at the bridle (N)
  double lineElevationRad = 0.0;        ///< the line's angle above the horizontal, hand to kite (rad)
  Vec3 aeroForceWorldN = Vec3::Zero();  ///< the aerodynamic force at trim (N, world)
  double pitchStiffnessNmPerRad = 0.0;  ///< d(pitch moment)/dα at trim (N·m/rad); < 0 is stable
};

/// World-from-body attitude for angle of attack α (rad): body x = world +Z, body y =
/// (−cos α, sin α, 0), body z = (−sin α, −cos α, 0) (the windward face looks down at the flyer).
Quat trimOrientation(double alphaRad);

/// The aerodynamic plus gravity moment about the bridle (N·m) at α, positive when it
/// tends to raise α (turn the sail more across the wind).
double pitchMomentAboutBridleNm(const KiteAero& kite, double alphaRad, const TrimConditions& c);

/// The stable trim: the α in (0.5°, 89.5°) where the pitch moment about the bridle
/// crosses zero from positive to negative, with the line tension and angle there.
/// Fails when there is none, or when the net force would not hold the line taut
/// from below (the kite cannot fly).
Result<TrimResult> findTrim(const KiteAero& kite, const TrimConditions& c);

}  // namespace tako::aero
