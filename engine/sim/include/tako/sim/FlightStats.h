#pragma once
/// sim/FlightStats: what a run reports about each kite. Each step the world hands a
/// KiteSample to a KiteRecorder, which keeps the statistics of the second half of the
/// run (after launch) and the worst values over the whole run.

#include "tako/core/Math.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace tako::sim {

/// Mean and standard deviation by Welford's update (stable for long runs).
class RunningStats {
 public:
  void add(double x) {
    ++m_count;
    const double delta = x - m_mean;
    m_mean += delta / static_cast<double>(m_count);
    m_m2 += delta * (x - m_mean);
    m_min = std::min(m_min, x);
    m_max = std::max(m_max, x);
  }
  std::uint64_t count() const { return m_count; }
  double mean() const { return m_count ? m_mean : 0.0; }
  /// Population standard deviation.
  double stddev() const { return m_count > 1 ? std::sqrt(m_m2 / static_cast<double>(m_count)) : 0.0; }
  double min() const { return m_count ? m_min : 0.0; }
  double max() const { return m_count ? m_max : 0.0; }

 private:
  std::uint64_t m_count = 0;
  double m_mean = 0.0, m_m2 = 0.0;
  double m_min = std::numeric_limits<double>::infinity();
  double m_max = -std::numeric_limits<double>::infinity();
};

/// Where a kite is in its flight.
enum class KiteState { Flying, Grounded, Cut };
const char* kiteStateName(KiteState state);

/// One step's measurements of one kite.
struct KiteSample {
  double timeS = 0.0;
  Vec3 kitePositionM = Vec3::Zero();   ///< centre of gravity (world, m)
  Vec3 handPositionM = Vec3::Zero();   ///< the flyer's hand (world, m)
  double tensionAtHandN = 0.0;         ///< string tension at the hand (N), filtered; the whole pull incl. the extension limit's share
  double tensionAtKiteN = 0.0;         ///< string tension at the kite (N), filtered; the same
  double maxStrain = 0.0;              ///< worst segment strain of string and tails this step (fraction)
  double angleOfAttackDeg = 0.0;       ///< the kite's mean angle of attack (deg)
  double lineOutM = 0.0;               ///< string length paid out (m)
  Vec3 windAtKiteMps = Vec3::Zero();   ///< the wind at the kite's CG (world, m/s)
  /// Unit vector from the hand toward the kite along the string's first segment (world);
  /// the direction a haptic device renders the tension in.
  Vec3 lineDirectionAtHand = Vec3::UnitY();
  KiteState state = KiteState::Flying;
};

/// Derived geometry of a sample relative to the wind.
/// Elevation: angle of the hand-to-kite line above the horizontal (deg).
double elevationDeg(const KiteSample& s);
/// Lateral offset: the kite's distance from the vertical plane through the hand
/// along the mean wind direction `windDirWorld` (horizontal unit vector) (m).
double lateralOffsetM(const KiteSample& s, const Vec3& windDirWorld);

/// Summary of one kite over a run.
struct KiteSummary {
  std::string kite;
  KiteState state = KiteState::Flying;
  Vec3 finalPositionM = Vec3::Zero();
  double altitudeMeanM = 0.0, altitudeStdM = 0.0;
  double elevationMeanDeg = 0.0, elevationStdDeg = 0.0;
  double tensionMeanN = 0.0, tensionStdN = 0.0;
  double tensionMaxN = 0.0;            ///< over the whole run (N)
  double maxStrain = 0.0;              ///< over the whole run (fraction; 0.01 is 1 %)
  double lateralStdM = 0.0;
  double lateralMeanM = 0.0;
  double angleOfAttackMeanDeg = 0.0, angleOfAttackStdDeg = 0.0;
  double lineOutM = 0.0;
  double groundedAtS = -1.0;           ///< first time it was grounded (s), −1 if never
};

class KiteRecorder {
 public:
  /// statsFromS: samples at or after this time enter the means (the second half of the run).
  KiteRecorder(std::string kiteName, double statsFromS, Vec3 windDirWorld)
      : m_name(std::move(kiteName)), m_statsFromS(statsFromS), m_windDir(std::move(windDirWorld)) {}
  void add(const KiteSample& s);
  KiteSummary summary() const;

 private:
  std::string m_name;
  double m_statsFromS;
  Vec3 m_windDir;
  KiteSample m_last;
  RunningStats m_altitude, m_elevation, m_tension, m_lateral, m_alpha;
  double m_tensionMax = 0.0, m_maxStrain = 0.0, m_groundedAtS = -1.0;
};

}  // namespace tako::sim
