#pragma once
/// fluid/Gusts: the wind's statistics without a grid — the log-law mean profile,
/// seeded Ornstein–Uhlenbeck gusts and turbulence, and ProfileWind, a cheap
/// grid-free wind (the original simulator's constant-wind fallback, plus height
/// and gusts) with the same sampling API as WindField.

#include "tako/core/Heightfield.h"
#include "tako/core/Math.h"
#include "tako/core/Rng.h"
#include "tako/core/StateHash.h"
#include "tako/fluid/EnvironmentDef.h"

#include <span>

namespace tako::fluid {

/// Log-law factor U(h)/U(h_ref) = ln((h + z0)/z0) / ln((h_ref + z0)/z0) for a height
/// h above ground (m); 0 at and below the ground, so it is continuous there.
double logLawFactor(double heightAboveGroundM, double referenceHeightM, double roughnessLengthM);

/// A stationary Ornstein–Uhlenbeck process x with mean 0, standard deviation σ and
/// autocorrelation exp(−|t|/τ), advanced with its exact discrete update (valid for
/// any dt): x ← x·e^(−dt/τ) + σ·sqrt(1 − e^(−2dt/τ))·N(0, 1).
class OrnsteinUhlenbeck {
 public:
  OrnsteinUhlenbeck() = default;
  /// Starts from a draw of the stationary distribution (so statistics hold from t = 0).
  OrnsteinUhlenbeck(double stddev, double timeScaleS, Rng rng);
  /// Advances by dtS (s) and returns the new value.
  double step(double dtS);
  double value() const { return m_value; }
  void hashInto(StateHash& h) const;

 private:
  double m_stddev = 0.0, m_timeScaleS = 1.0, m_value = 0.0;
  double m_cachedDtS = -1.0, m_decay = 0.0, m_kick = 0.0;
  Rng m_rng;
};

/// The inflow's time-varying part: along-wind gust factor and two cross components.
class GustModel {
 public:
  GustModel() = default;
  /// Independent sub-streams of `rng` for the three components.
  GustModel(const WindDef& wind, const Rng& rng);
  void step(double dtS);
  /// Speed multiplier 1 + g(t) (dimensionless), clamped to ≥ 0.
  double speedFactor() const;
  /// Cross-wind (horizontal, 90° left of the wind) and vertical components as fractions of the mean speed.
  double crossFraction() const { return m_cross.value(); }
  double verticalFraction() const { return m_vertical.value(); }
  void hashInto(StateHash& h) const;

 private:
  OrnsteinUhlenbeck m_along, m_cross, m_vertical;
};

/// The unit vector the wind blows toward for a direction in degrees (0 = +X, 90 = +Z).
Vec3 windDirection(double directionDeg);

/// Grid-free wind: log-law mean over the terrain plus uniform gusts.
class ProfileWind {
 public:
  ProfileWind(const WindDef& wind, Heightfield terrain, const Rng& rng);
  /// Advances the gusts by dtS (s).
  void step(double dtS);
  /// Wind velocity (m/s, world) at a point (m, world); zero at and below the ground.
  Vec3 velocityAt(const Vec3& pointWorldM) const;
  void sample(std::span<const Vec3> pointsWorldM, std::span<Vec3> outMps) const;
  /// Changes the mean speed (m/s) and direction (deg toward, 0 = +X) at once.
  void setWind(double speedMps, double directionDeg);
  const Heightfield& terrain() const { return m_terrain; }
  void hashInto(StateHash& h) const;

 private:
  WindDef m_wind;
  Heightfield m_terrain;
  GustModel m_gusts;
  double m_timeS = 0.0;
};

}  // namespace tako::fluid
