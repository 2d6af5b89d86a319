#pragma once
/// tools/stress/LongRun: a long flight (an hour by default) in gusty wind, watched for the
/// slow failures a short run cannot show: the line's length drifting, energy growing
/// without a source, memory growing. Also a windless drop, where no source exists at all
/// and the kite's and line's mechanical energy may only fall. Used by `tako-stress
/// --long-run` and by tests/robust (shortened).

#include "tako/core/Result.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tako::stress {

/// The long flight's settings (a scenario built in code; see longRunScenario()).
struct LongRunOptions {
  double durationS = 3600.0;    ///< simulated time (s)
  double windSpeedMps = 8.0;    ///< mean wind at 10 m (m/s)
  double gustAmplitude = 0.25;  ///< gust standard deviation / mean (–)
  double lineLengthM = 50.0;    ///< (m)
  std::uint64_t seed = 7;
  int windows = 12;  ///< equal time windows the statistics are split into
};

/// One window's statistics.
struct LongRunWindow {
  double startS = 0.0, endS = 0.0;
  double energyMeanJ = 0.0;  ///< kite KE + PE, line PE (J, PE from y = 0)
  double energyMaxJ = 0.0;
  double restLengthM = 0.0;       ///< line's unstretched length at the window's end (m)
  double chordLengthMeanM = 0.0;  ///< mean of the line's stretched length, Σ|node i+1 − node i| (m)
  double tensionMeanN = 0.0;
  double residentMb = 0.0;  ///< the process's resident memory at the window's end (MB)
};

/// What a long run gave.
struct LongRunResult {
  std::string status;  ///< the world's status at the end ("ok" unless it failed)
  double simTimeS = 0.0, wallTimeS = 0.0;
  std::uint64_t steps = 0;
  std::vector<LongRunWindow> windows;
  double restLengthDriftM = 0.0;  ///< |rest length at the end − at the start| (m)
  double energySlopeJPerH = 0.0;  ///< least-squares slope of the window means after the first (J/h)
  double energyMeanJ = 0.0;       ///< the mean over those windows (J)
  double residentGrowthMb = 0.0;  ///< resident memory at the end − after the first window (MB)
  double maxStrain = 0.0;
};

/// Flies the long run. Errors: the scenario cannot be built.
Result<LongRunResult> runLongFlight(const LongRunOptions& options);

/// The windless drop: the kite launched at 40° on `lineLengthM` with no wind, flown for
/// `durationS`; returns the largest ratio of its mechanical energy (kite KE + PE, line PE;
/// omitting rotation and the line's KE can only lower it) to the energy at release.
struct DropResult {
  std::string status;
  double initialEnergyJ = 0.0;
  double maxEnergyJ = 0.0;  ///< largest energy after release (J)
  double finalEnergyJ = 0.0;
};
Result<DropResult> runWindlessDrop(double lineLengthM, double durationS, double dtS);

/// The process's resident set now (MB), from /proc/self/statm; −1 where it is missing.
double residentMb();

}  // namespace tako::stress
