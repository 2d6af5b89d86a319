#pragma once
// An independent quasi-static model of a single-rectangle kite on its line, for the
// flight tests. It shares only the coefficient tables and the kite's geometry with
// the engine — not KiteAero, not Bullet — and solves, in the vertical plane along
// the wind:
//   1. the kite's pitch balance about the bridle (aero force at the working point
//      r(α)·c from the leading edge, gravity at the CG, the tails' drag and weight
//      at their attachment), for the stable α;
//   2. the kite's force balance, for the line's pull at the bridle;
//   3. the line from the kite down to the hand, integrated along its length with its
//      own weight and cross-flow cylinder drag (Eq. 2), for the tension at the hand
//      and the elevation of the hand-to-kite line.
// The kite's altitude sets the wind it feels, so 1–3 repeat until the altitude settles.

#include "tako/aero/Coefficients.h"
#include "tako/aero/KiteDef.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <functional>

namespace tako::sim::test {

struct QuasiStaticInput {
  const aero::KiteDef* kite = nullptr;
  const aero::CoefficientTables* tables = nullptr;
  aero::CoefficientModel model = aero::CoefficientModel::Bounded;
  double lineLengthM = 30.0;
  double handHeightM = 1.5;          ///< above the ground (m)
  double groundHeightM = 0.0;        ///< ground under the flyer (m, world Y)
  double gravityMps2 = 9.81;
  double airDensityKgM3 = 1.225;
  /// Horizontal wind speed along the flying direction (m/s) at a world height (m).
  std::function<double(double heightWorldM)> windSpeedAt;
};

struct QuasiStaticResult {
  double alphaDeg = 0.0;
  double tensionAtKiteN = 0.0;
  double tensionAtHandN = 0.0;
  double elevationDeg = 0.0;       ///< hand-to-kite line above the horizontal (deg)
  double kiteAltitudeM = 0.0;      ///< the bridle's world height (m)
  double windAtKiteMps = 0.0;
};

Result<QuasiStaticResult> solveQuasiStatic(const QuasiStaticInput& in);

}  // namespace tako::sim::test
