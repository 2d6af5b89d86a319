#include "tako/sim/FlightStats.h"

#include <algorithm>

namespace tako::sim {

const char* kiteStateName(KiteState state) {
  switch (state) {
    case KiteState::Flying: return "flying";
    case KiteState::Grounded: return "grounded";
    case KiteState::Cut: return "cut";
  }
  return "?";
}

double elevationDeg(const KiteSample& s) {
  const Vec3 d = s.kitePositionM - s.handPositionM;
  const double horizontal = std::hypot(d.x(), d.z());
  return radToDeg(std::atan2(d.y(), horizontal));
}

double lateralOffsetM(const KiteSample& s, const Vec3& windDirWorld) {
  // The horizontal unit vector across the wind: up × wind.
  const Vec3 across = worldUp().cross(windDirWorld).normalized();
  return (s.kitePositionM - s.handPositionM).dot(across);
}

void KiteRecorder::add(const KiteSample& s) {
  m_last = s;
  m_tensionMax = std::max(m_tensionMax, s.tensionAtHandN);
  m_maxStrain = std::max(m_maxStrain, s.maxStrain);
  if (s.state == KiteState::Grounded && m_groundedAtS < 0.0) m_groundedAtS = s.timeS;
  if (s.timeS < m_statsFromS) return;
  m_altitude.add(s.kitePositionM.y());
  m_elevation.add(elevationDeg(s));
  m_tension.add(s.tensionAtHandN);
  m_lateral.add(lateralOffsetM(s, m_windDir));
  m_alpha.add(s.angleOfAttackDeg);
}

KiteSummary KiteRecorder::summary() const {
  KiteSummary out;
  out.kite = m_name;
  out.state = m_last.state;
  out.finalPositionM = m_last.kitePositionM;
  out.altitudeMeanM = m_altitude.mean();
  out.altitudeStdM = m_altitude.stddev();
  out.elevationMeanDeg = m_elevation.mean();
  out.elevationStdDeg = m_elevation.stddev();
  out.tensionMeanN = m_tension.mean();
  out.tensionStdN = m_tension.stddev();
  out.tensionMaxN = m_tensionMax;
  out.maxStrain = m_maxStrain;
  out.lateralMeanM = m_lateral.mean();
  out.lateralStdM = m_lateral.stddev();
  out.angleOfAttackMeanDeg = m_alpha.mean();
  out.angleOfAttackStdDeg = m_alpha.stddev();
  out.lineOutM = m_last.lineOutM;
  out.groundedAtS = m_groundedAtS;
  return out;
}

}  // namespace tako::sim
