#pragma once
/// aero/Coefficients: the measured flat-plate tables (CL, CD against the angle of
/// attack at aspect ratios 0.68 and 1.48, and the working point r) read from
/// content/aero/*.csv, and the two coefficient models built on them:
///   paper   — the seed paper's rules (table ≤ 45°, Wang's extension above, linear
///             blend in AR, clamped outside 0.68–1.48);
///   bounded — the same tables ≤ 45°, a normal-force model bounded at ≈ 1.17 above,
///             and an aspect-ratio model reaching 0.3–3 (docs/aero.md gives the
///             equations and sources).
/// Angles are radians in the API; degrees only in the CSV files.

#include "tako/core/Result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace tako::aero {

/// Which coefficient model a kite uses ("paper" | "bounded" in files).
enum class CoefficientModel { Paper, Bounded };

/// The model's file name ("paper" or "bounded").
const char* coefficientModelName(CoefficientModel model);

/// One lift/drag table at a single aspect ratio, uniform steps in α.
struct LiftDragTable {
  double aspectRatio = 0.0;      ///< b/c of the plate the table was measured on
  std::vector<double> alphaRad;  ///< angle of attack (rad), strictly increasing, uniform step
  std::vector<double> cl;        ///< lift coefficient (–)
  std::vector<double> cd;        ///< drag coefficient (–)
};

/// The working-point table r(α): distance from the leading edge divided by the chord.
struct WorkingPointTable {
  std::vector<double> alphaRad;  ///< angle of attack (rad), strictly increasing, uniform step
  std::vector<double> r;         ///< working point / chord (–)
};

/// Every table the models need.
struct CoefficientTables {
  LiftDragTable lowAr;   ///< the AR 0.68 table
  LiftDragTable highAr;  ///< the AR 1.48 table
  WorkingPointTable workingPoint;
};

/// Reads a CL/CD table (columns alpha_deg, cl, cd; '#' lines are comments).
/// Errors name the file, the line and the column: missing columns, unparsable or
/// non-finite numbers, α not strictly increasing, uneven steps (gaps), and a range
/// that does not run from 0° to 45°.
Result<LiftDragTable> loadLiftDragTable(const std::filesystem::path& path, double aspectRatio);
/// Reads the working-point table (columns alpha_deg, r; 20°–90°, r in [0, 1], non-decreasing).
Result<WorkingPointTable> loadWorkingPointTable(const std::filesystem::path& path);
/// Reads all three tables from a folder (default: contentPath("aero")).
Result<CoefficientTables> loadCoefficientTables(const std::filesystem::path& folder);
/// Reads all three tables from contentPath("aero").
Result<CoefficientTables> loadCoefficientTables();

/// Coefficients at one angle of attack.
struct Coefficients {
  double cl = 0.0;  ///< lift coefficient (–), force perpendicular to the airflow
  double cd = 0.0;  ///< drag coefficient (–), force along the airflow
};

/// CL and CD of a flat plate of aspect ratio `aspectRatio` (b/c) at α = `alphaRad`
/// (clamped to [0, π/2]) under `model`.
Coefficients evaluateCoefficients(const CoefficientTables& tables, CoefficientModel model, double aspectRatio,
                                  double alphaRad);
/// The working point r(α) (–, from the leading edge, per chord); the same in both models:
/// r(20°) below 20°, the table from 20° to 90°.
double workingPoint(const CoefficientTables& tables, double alphaRad);

/// The independent figures the bounded model uses (docs/aero.md), exposed for tests.
namespace bounded {
/// Aspect ratios the bounded model is defined on; outside, AR is clamped to this range.
inline constexpr double kMinAspectRatio = 0.3;
inline constexpr double kMaxAspectRatio = 3.0;
/// Flat-plate stall angle (rad) against AR (Torres & Mueller 2004), piecewise linear, clamped.
double stallAngleRad(double aspectRatio);
/// Low-AR lift slope (per rad), Helmbold / Lowry–Polhamus: 2π·AR / (2 + √(AR² + 4)).
double liftSlopePerRad(double aspectRatio);
/// High-α normal-force coefficient (Hoerner with Lindenburg's AR correction, ECN rx01004).
double normalForceHighAlpha(double alphaRad, double aspectRatio);
}  // namespace bounded

}  // namespace tako::aero
