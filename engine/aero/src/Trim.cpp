#include "tako/aero/Trim.h"

#include <cmath>

namespace tako::aero {
namespace {

struct Balance {
  Vec3 aeroForceWorldN;
  Vec3 momentAboutBridleWorldNm;
};

Balance balanceAt(const KiteAero& kite, double alphaRad, const TrimConditions& c) {
  KiteAeroState s;
  s.orientationWorldFromBody = trimOrientation(alphaRad);
  s.areaFactor = c.areaFactor;
  const AeroLoads loads = kite.evaluate(s, Vec3(c.windSpeedMps, 0.0, 0.0), c.airDensityKgM3);
  // Moments about the bridle: the line's pull passes through it, so only the aero
  // loads and gravity (acting at the CG) remain.
  const Vec3 cgFromBridle = -(s.orientationWorldFromBody * kite.bridleBodyM());
  const Vec3 weight(0.0, -kite.massProperties().massKg * c.gravityMps2, 0.0);
  return {loads.forceWorldN, loads.momentAboutCgWorldNm + cgFromBridle.cross(loads.forceWorldN + weight)};
}

}  // namespace

Quat trimOrientation(double alphaRad) {
  const double ca = std::cos(alphaRad), sa = std::sin(alphaRad);
  Mat3 m;
  m.col(0) = Vec3(0.0, 0.0, 1.0);
  m.col(1) = Vec3(-ca, sa, 0.0);
  m.col(2) = Vec3(-sa, -ca, 0.0);
  return Quat(m);
}

double pitchMomentAboutBridleNm(const KiteAero& kite, double alphaRad, const TrimConditions& c) {
  // A positive rotation about body x (= world +Z) lowers α, hence the minus sign.
  return -balanceAt(kite, alphaRad, c).momentAboutBridleWorldNm.z();
}

Result<TrimResult> findTrim(const KiteAero& kite, const TrimConditions& c) {
  // Scan in 0.5° steps for a + → − crossing (restoring), then bisect it.
  const double step = degToRad(0.5);
  double a0 = step, m0 = pitchMomentAboutBridleNm(kite, a0, c);
  for (double a1 = a0 + step; a1 < degToRad(89.5) + 1e-12; a1 += step) {
    const double m1 = pitchMomentAboutBridleNm(kite, a1, c);
    if (m0 > 0.0 && m1 <= 0.0) {
      double lo = a0, hi = a1;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (pitchMomentAboutBridleNm(kite, mid, c) > 0.0 ? lo : hi) = mid;
      }
      TrimResult t;
      t.alphaRad = 0.5 * (lo + hi);
      const Balance b = balanceAt(kite, t.alphaRad, c);
      const Vec3 weight(0.0, -kite.massProperties().massKg * c.gravityMps2, 0.0);
      // The line balances aero force and weight; it must pull down and upwind.
      const Vec3 pull = b.aeroForceWorldN + weight;
      t.aeroForceWorldN = b.aeroForceWorldN;
      t.tensionN = pull.norm();
      t.lineElevationRad = std::atan2(pull.y(), pull.x());
      const double h = degToRad(0.05);
      t.pitchStiffnessNmPerRad =
          (pitchMomentAboutBridleNm(kite, t.alphaRad + h, c) - pitchMomentAboutBridleNm(kite, t.alphaRad - h, c)) /
          (2.0 * h);
      if (pull.y() <= 0.0 || pull.x() <= 0.0) {
        return makeError("", "trim",
                         "at the trim angle the kite's net force does not hold the line taut from below "
                         "(too little lift for its weight)");
      }
      return t;
    }
    a0 = a1;
    m0 = m1;
  }
  return makeError("", "trim",
                   "no stable trim: the pitch moment about the bridle never turns from raising to lowering α");
}

}  // namespace tako::aero
