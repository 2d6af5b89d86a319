#pragma once
/// design/Analysis: what `tako design` reads from a flight — the frequency and damping
/// of a kite's oscillation from its time series, whether it flies, and the design
/// parameters a sweep may vary (applied to a KiteDef before the world is built).
/// It knows nothing of processes, tables or plots (tools/design/main.cpp).

#include "tako/aero/KiteDef.h"
#include "tako/core/Result.h"

#include <optional>
#include <string>
#include <vector>

namespace tako::design {

/// A decaying (or growing) oscillation fitted to a series' successive extremes.
struct Oscillation {
  int peaks = 0;                  ///< half-cycle extremes above the noise floor that entered the fit
  std::optional<double> frequencyHz;   ///< mean frequency (Hz); none with fewer than 3 peaks
  /// Damping ratio ζ from the logarithmic decrement δ of successive extremes,
  /// ζ = δ / √(4π² + δ²); negative when the oscillation grows. None with fewer than 3 peaks.
  std::optional<double> dampingRatio;
  double firstAmplitude = 0.0;    ///< the first extreme's distance from the settled value (series unit)
};

/// Fits the oscillation of `values` (sampled at `timesS`, s) after `fromS` about its
/// settled value (the mean of the last quarter). Extremes closer than `noiseFloor`
/// (series unit) to it end the fit (or are skipped before the first one that is not).
Oscillation analyseOscillation(const std::vector<double>& timesS, const std::vector<double>& values, double fromS,
                               double noiseFloor);

/// A design parameter a sweep may vary.
struct DesignField {
  const char* name;         ///< as written after --vary, e.g. "bridle_y_m"
  const char* description;  ///< what it changes, with the unit
};
/// Every field --vary accepts.
const std::vector<DesignField>& designFields();

/// The field's current value on `kite` (its file's value or the effective one).
Result<double> fieldValue(const aero::KiteDef& kite, const std::string& field);
/// Sets `field` to `value` on `kite`. Errors: an unknown field (the known ones are
/// listed), a value the kite cannot have (a bridle off the sail, a non-positive length
/// or stiffness, tails on a kite without tails).
Status applyField(aero::KiteDef& kite, const std::string& field, double value);

/// Whether a run counts as flying, and why not.
struct Flyability {
  bool flies = false;
  std::string reason;  ///< empty when it flies
};
/// A kite flies when the run ends ok, the kite is still flying (never grounded, not
/// cut) and its mean line elevation is at least `minElevationDeg`.
Flyability judgeFlight(const std::string& status, const std::string& kiteState, bool everGrounded,
                       double elevationMeanDeg, double minElevationDeg);

}  // namespace tako::design
