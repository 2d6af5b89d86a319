#include "tako/haptics/ForceShaper.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tako::haptics {

Status validate(const ForceShapingDef& def) {
  if (!std::isfinite(def.betaF) || def.betaF < 0.0) return makeError("", "shaping.beta_f", "expected a finite number >= 0");
  if (!std::isfinite(def.maxForceN) || def.maxForceN <= 0.0) return makeError("", "shaping.max_force_n", "expected a finite number > 0");
  if (!std::isfinite(def.rampSlopeNps) || def.rampSlopeNps <= 0.0) return makeError("", "shaping.ramp_slope_n_per_s", "expected a finite number > 0");
  if (!std::isfinite(def.lowPassTimeConstantS) || def.lowPassTimeConstantS <= 0.0) return makeError("", "shaping.low_pass_tau_s", "expected a finite number > 0");
  if (!std::isfinite(def.watchdogS) || def.watchdogS <= 0.0) return makeError("", "shaping.watchdog_s", "expected a finite number > 0");
  return Status::success();
}

ForceShaper::ForceShaper(const ForceShapingDef& def) : m_def(def) { assert(validate(def).ok()); }

double ForceShaper::lowPassDelayS(double tauS, double periodS) {
  const double a = 1.0 - std::exp(-periodS / tauS);
  return (1.0 - a) / a * periodS;
}

void ForceShaper::zero(ShaperState state) {
  // Every way to zero also forgets the filter and the ramp, so output comes back
  // only through a fresh ramp-in.
  m_state = state;
  m_filteredN.setZero();
  m_lastMagnitudeN = 0.0;
  m_rampStartS.reset();
}

Vec3 ForceShaper::update(double nowS, const HandFeedback* feedback, bool fresh, bool enabled, double deviceMaxForceN) {
  const double dtS = m_lastTickS ? std::max(0.0, nowS - *m_lastTickS) : 0.0;
  m_lastTickS = nowS;
  if (feedback != nullptr && fresh) m_lastFreshS = nowS;

  // Watchdog: a simulation that stopped publishing gets zero force, at once and
  // not filtered, once watchdogS has passed since the last new feedback.
  // (1 ns of slack so that clock rounding never stretches the 10 ms.)
  if (feedback == nullptr || !m_lastFreshS || nowS - *m_lastFreshS >= m_def.watchdogS - 1e-9) {
    if (m_lastFreshS && !m_watchdogTripped) {
      m_watchdogTripped = true;
      ++m_watchdogTrips;
    }
    zero(ShaperState::NoFeedback);
    return Vec3::Zero();
  }
  m_watchdogTripped = false;

  // A NaN or infinite tension or direction: zero in this very tick.
  if (!std::isfinite(feedback->tensionN) || !allFinite(feedback->directionWorld)) {
    if (fresh) ++m_nonFinite;
    zero(ShaperState::Fault);
    return Vec3::Zero();
  }
  if (!enabled) {
    zero(ShaperState::Off);
    return Vec3::Zero();
  }

  // MODEL.md §4.2: the device renders β_F times the tension at the hand, pulling the
  // hand toward the kite along the string. A string cannot push: tension < 0 is 0.
  const double lengthOfDirection = feedback->directionWorld.norm();
  const Vec3 direction = lengthOfDirection > 1e-9 ? Vec3(feedback->directionWorld / lengthOfDirection) : Vec3::Zero();
  const Vec3 rawN = m_def.betaF * std::max(0.0, feedback->tensionN) * direction;

  // First-order low-pass y += a (x − y), a = 1 − e^(−dt/τ): exact for a held input,
  // so irregular (fake-clock) tick spacing is handled; delay (1 − a)/a · dt.
  if (!m_rampStartS) {
    m_rampStartS = nowS;
    m_filteredN.setZero();
  }
  const double a = dtS > 0.0 ? 1.0 - std::exp(-dtS / m_def.lowPassTimeConstantS) : 0.0;
  m_filteredN += a * (rawN - m_filteredN);

  // Clamp to the smaller of our maximum and the device's.
  const double maxN = std::min(m_def.maxForceN, deviceMaxForceN);
  double limitN = maxN;
  // Ramp-in (vendor SDKs do the same, MODEL.md): until slope·t reaches the maximum,
  // the magnitude may rise by at most slope·dt per tick and never above slope·t.
  const double sinceRampS = nowS - *m_rampStartS;
  const bool ramping = sinceRampS * m_def.rampSlopeNps < maxN;
  if (ramping) {
    limitN = std::min({limitN, m_def.rampSlopeNps * sinceRampS, m_lastMagnitudeN + m_def.rampSlopeNps * dtS});
  }
  Vec3 outN = m_filteredN;
  const double magnitudeN = outN.norm();
  if (magnitudeN > limitN) outN *= limitN / magnitudeN;
  m_lastMagnitudeN = outN.norm();
  m_state = ramping ? ShaperState::Ramping : ShaperState::Active;
  return outN;
}

Vec3 limitForDevice(const Vec3& forceN, double maxForceN, bool& clamped, bool& nonFinite) {
  clamped = false;
  nonFinite = !allFinite(forceN) || !std::isfinite(maxForceN);
  if (nonFinite) return Vec3::Zero();
  const double limitN = std::max(0.0, maxForceN);
  // Divide by the largest component first so a huge (but finite) force cannot
  // overflow the norm to infinity and lose its direction.
  const double largestN = forceN.cwiseAbs().maxCoeff();
  if (largestN == 0.0) return forceN;
  const Vec3 scaled = forceN / largestN;
  const double scaledNorm = scaled.norm();
  if (largestN <= limitN / scaledNorm && forceN.norm() <= limitN) return forceN;
  clamped = true;
  Vec3 out = scaled * (limitN / scaledNorm);
  // Rounding in the product may land an ulp over the limit: step back below it.
  while (out.norm() > limitN) out *= (1.0 - 1e-12);
  return out;
}

}  // namespace tako::haptics
