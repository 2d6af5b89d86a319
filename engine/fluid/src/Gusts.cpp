#include "tako/fluid/Gusts.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tako::fluid {

double logLawFactor(double heightAboveGroundM, double referenceHeightM, double roughnessLengthM) {
  // Why: the neutral atmospheric surface layer, U(z) ∝ ln(z/z0); shifting by z0 puts
  // U = 0 exactly at the ground instead of at z = z0, so the profile is continuous.
  if (heightAboveGroundM <= 0.0) return 0.0;
  return std::log((heightAboveGroundM + roughnessLengthM) / roughnessLengthM) /
         std::log((referenceHeightM + roughnessLengthM) / roughnessLengthM);
}

OrnsteinUhlenbeck::OrnsteinUhlenbeck(double stddev, double timeScaleS, Rng rng)
    : m_stddev(stddev), m_timeScaleS(timeScaleS), m_rng(rng) {
  m_value = m_stddev > 0.0 ? m_stddev * m_rng.normal() : 0.0;
}

double OrnsteinUhlenbeck::step(double dtS) {
  if (m_stddev <= 0.0) return m_value;
  // Why: the exact transition of the OU process keeps σ and τ right for any dt.
  if (dtS != m_cachedDtS) {
    m_cachedDtS = dtS;
    m_decay = std::exp(-dtS / m_timeScaleS);
    m_kick = m_stddev * std::sqrt(1.0 - m_decay * m_decay);
  }
  m_value = m_value * m_decay + m_kick * m_rng.normal();
  return m_value;
}

void OrnsteinUhlenbeck::hashInto(StateHash& h) const {
  h.add(m_value);
  for (auto s : m_rng.state()) h.add(s);
}

GustModel::GustModel(const WindDef& wind, const Rng& rng)
    : m_along(wind.gust.amplitudeFraction, wind.gust.timeScaleS, rng.fork(1)),
      m_cross(wind.turbulence.intensity, wind.turbulence.timeScaleS, rng.fork(2)),
      m_vertical(wind.turbulence.intensity, wind.turbulence.timeScaleS, rng.fork(3)) {}

void GustModel::step(double dtS) {
  m_along.step(dtS);
  m_cross.step(dtS);
  m_vertical.step(dtS);
}

double GustModel::speedFactor() const { return std::max(0.0, 1.0 + m_along.value()); }

void GustModel::hashInto(StateHash& h) const {
  m_along.hashInto(h);
  m_cross.hashInto(h);
  m_vertical.hashInto(h);
}

Vec3 windDirection(double directionDeg) {
  const double a = degToRad(directionDeg);
  return Vec3(std::cos(a), 0.0, std::sin(a));
}

ProfileWind::ProfileWind(const WindDef& wind, Heightfield terrain, const Rng& rng)
    : m_wind(wind), m_terrain(std::move(terrain)), m_gusts(wind, rng) {}

void ProfileWind::step(double dtS) {
  m_gusts.step(dtS);
  m_timeS += dtS;
}

Vec3 ProfileWind::velocityAt(const Vec3& p) const {
  const double ground = m_terrain.empty() ? 0.0 : m_terrain.heightAt(p.x(), p.z());
  const double f = logLawFactor(p.y() - ground, m_wind.referenceHeightM, m_wind.roughnessLengthM);
  const Vec3 d = windDirection(m_wind.directionDeg);
  const Vec3 cross(-d.z(), 0.0, d.x());
  const double u = m_wind.speedMps * f;
  return u * (m_gusts.speedFactor() * d + m_gusts.crossFraction() * cross + m_gusts.verticalFraction() * worldUp());
}

void ProfileWind::sample(std::span<const Vec3> points, std::span<Vec3> out) const {
  assert(points.size() == out.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = velocityAt(points[i]);
}

void ProfileWind::setWind(double speedMps, double directionDeg) {
  m_wind.speedMps = speedMps;
  m_wind.directionDeg = directionDeg;
}

void ProfileWind::hashInto(StateHash& h) const {
  h.add(m_timeS);
  h.add(m_wind.speedMps);
  h.add(m_wind.directionDeg);
  m_gusts.hashInto(h);
}

}  // namespace tako::fluid
