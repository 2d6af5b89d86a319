#include "tako/aero/Coefficients.h"

#include "Csv.h"

#include "tako/core/Math.h"
#include "tako/core/Paths.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace tako::aero {

const char* coefficientModelName(CoefficientModel model) {
  return model == CoefficientModel::Paper ? "paper" : "bounded";
}

Result<LiftDragTable> loadLiftDragTable(const std::filesystem::path& path, double aspectRatio) {
  auto table = csv::read(path, {"alpha_deg", "cl", "cd"});
  if (!table.ok()) return table.error();
  // The models read these tables from 0° to 45° (MODEL.md §3.2); anything else is a wrong file.
  TAKO_TRY(csv::checkUniformAxis(*table, 0, 0.0, 45.0));
  LiftDragTable out;
  out.aspectRatio = aspectRatio;
  for (std::size_t i = 0; i < table->values[0].size(); ++i) {
    out.alphaRad.push_back(degToRad(table->values[0][i]));
    out.cl.push_back(table->values[1][i]);
    out.cd.push_back(table->values[2][i]);
    if (table->values[2][i] < 0.0) {
      return makeError(table->file, "line " + std::to_string(table->lineOfRow[i]) + ", column cd",
                       "drag coefficients cannot be negative");
    }
  }
  return out;
}

Result<WorkingPointTable> loadWorkingPointTable(const std::filesystem::path& path) {
  auto table = csv::read(path, {"alpha_deg", "r"});
  if (!table.ok()) return table.error();
  TAKO_TRY(csv::checkUniformAxis(*table, 0, 20.0, 90.0));
  WorkingPointTable out;
  for (std::size_t i = 0; i < table->values[0].size(); ++i) {
    const double r = table->values[1][i];
    const std::string where = "line " + std::to_string(table->lineOfRow[i]) + ", column r";
    // r is a fraction of the chord; it moves back toward mid-chord as α grows (Ito & Komura).
    if (r < 0.0 || r > 1.0) return makeError(table->file, where, "r must lie in [0, 1], got " + std::to_string(r));
    if (!out.r.empty() && r < out.r.back()) return makeError(table->file, where, "r must not decrease with α");
    out.alphaRad.push_back(degToRad(table->values[0][i]));
    out.r.push_back(r);
  }
  return out;
}

Result<CoefficientTables> loadCoefficientTables(const std::filesystem::path& folder) {
  CoefficientTables t;
  auto low = loadLiftDragTable(folder / "ar0.68-cl-cd.csv", 0.68);
  if (!low.ok()) return low.error();
  auto high = loadLiftDragTable(folder / "ar1.48-cl-cd.csv", 1.48);
  if (!high.ok()) return high.error();
  auto wp = loadWorkingPointTable(folder / "center-of-pressure.csv");
  if (!wp.ok()) return wp.error();
  t.lowAr = std::move(*low);
  t.highAr = std::move(*high);
  t.workingPoint = std::move(*wp);
  return t;
}

Result<CoefficientTables> loadCoefficientTables() { return loadCoefficientTables(paths::contentPath("aero")); }

namespace {

constexpr double k45 = kPi / 4.0;

// Linear interpolation in a uniformly spaced axis, clamped at both ends.
double interpolate(const std::vector<double>& axis, const std::vector<double>& values, double x) {
  const double step = axis[1] - axis[0];
  const double u = (x - axis.front()) / step;
  if (u <= 0.0) return values.front();
  const auto last = axis.size() - 1;
  // The last sample is hit exactly even when the radian conversion rounds just below it.
  if (u >= static_cast<double>(last) - 1e-9) return values.back();
  const auto i = static_cast<std::size_t>(u);
  return lerp(values[i], values[i + 1], u - static_cast<double>(i));
}

Coefficients tableAt(const LiftDragTable& t, double alphaRad) {
  return {interpolate(t.alphaRad, t.cl, alphaRad), interpolate(t.alphaRad, t.cd, alphaRad)};
}

// Fraction of the way from the AR 0.68 table to the AR 1.48 table. The original code
// used 1 − t here (MODEL.md, "faults"); each table must come back at its own AR.
double blendFraction(const CoefficientTables& t, double aspectRatio) {
  return clamp((aspectRatio - t.lowAr.aspectRatio) / (t.highAr.aspectRatio - t.lowAr.aspectRatio), 0.0, 1.0);
}

Coefficients blendedTables(const CoefficientTables& t, double aspectRatio, double alphaRad) {
  const double f = blendFraction(t, aspectRatio);
  const Coefficients a = tableAt(t.lowAr, alphaRad);
  const Coefficients b = tableAt(t.highAr, alphaRad);
  return {lerp(a.cl, b.cl, f), lerp(a.cd, b.cd, f)};
}

// The seed paper (§3.2, Eq. 3 and 4): tables to 45°, Wang's extension above.
Coefficients paperModel(const CoefficientTables& t, double aspectRatio, double alphaRad) {
  if (alphaRad <= k45) return blendedTables(t, aspectRatio, alphaRad);
  const Coefficients c45 = blendedTables(t, aspectRatio, k45);
  return {c45.cl * std::sin(2.0 * alphaRad), c45.cd * (1.0 - std::cos(2.0 * alphaRad))};
}

// Normal and tangential force coefficients (plate axes), the form in which the
// bounded model is written: CN = CL cos α + CD sin α, CT = CD cos α − CL sin α.
struct NormalTangential {
  double cn = 0.0;
  double ct = 0.0;
};

NormalTangential toNormalTangential(Coefficients c, double alphaRad) {
  const double ca = std::cos(alphaRad), sa = std::sin(alphaRad);
  return {c.cl * ca + c.cd * sa, c.cd * ca - c.cl * sa};
}

Coefficients fromNormalTangential(NormalTangential n, double alphaRad) {
  const double ca = std::cos(alphaRad), sa = std::sin(alphaRad);
  return {n.cn * ca - n.ct * sa, n.cn * sa + n.ct * ca};
}

// Above 45° the normal force fades from the value at 45° to Hoerner/Lindenburg's
// curve with weight sin 2α (1 at 45°, 0 at 90°), and the small tangential part
// fades to zero the same way: continuous at 45°, CN(90°) ≈ 1.17, CL(90°) = 0.
NormalTangential highAlpha(NormalTangential at45, double aspectRatio, double alphaRad) {
  const double w = std::sin(2.0 * alphaRad);
  const double cn = bounded::normalForceHighAlpha(alphaRad, aspectRatio) +
                    (at45.cn - bounded::normalForceHighAlpha(k45, aspectRatio)) * w;
  return {cn, at45.ct * w};
}

// One table over 0–90° with the bounded extension at the table's own AR.
NormalTangential tableBounded(const LiftDragTable& t, double alphaRad) {
  if (alphaRad <= k45) return toNormalTangential(tableAt(t, alphaRad), alphaRad);
  return highAlpha(toNormalTangential(tableAt(t, k45), k45), t.aspectRatio, alphaRad);
}

// The bounded model below 45°: the tables inside 0.68–1.48; outside, the nearest
// table stretched along α so that its stall follows Torres & Mueller's stall angle,
// scaled so that its lift slope follows Helmbold's (never above the table's own).
NormalTangential boundedLow(const CoefficientTables& t, double aspectRatio, double alphaRad) {
  const double lo = t.lowAr.aspectRatio, hi = t.highAr.aspectRatio;
  if (aspectRatio >= lo && aspectRatio <= hi) {
    const double f = blendFraction(t, aspectRatio);
    const NormalTangential a = tableBounded(t.lowAr, alphaRad), b = tableBounded(t.highAr, alphaRad);
    return {lerp(a.cn, b.cn, f), lerp(a.ct, b.ct, f)};
  }
  const LiftDragTable& ref = aspectRatio < lo ? t.lowAr : t.highAr;
  const double s = bounded::stallAngleRad(ref.aspectRatio) / bounded::stallAngleRad(aspectRatio);
  const double k =
      std::min(1.0, bounded::liftSlopePerRad(aspectRatio) / (bounded::liftSlopePerRad(ref.aspectRatio) * s));
  // Stretch CL and the tangential part (not CN), so that the lift peak lands exactly
  // on the stall angle; CN then follows from CL = CN cos α − CT sin α (α ≤ 45° here).
  const double beta = std::min(s * alphaRad, kPi / 2.0);
  const NormalTangential n = tableBounded(ref, beta);
  const double cl = k * fromNormalTangential(n, beta).cl;
  const double ct = k * n.ct;
  return {(cl + ct * std::sin(alphaRad)) / std::cos(alphaRad), ct};
}

Coefficients boundedModel(const CoefficientTables& t, double aspectRatio, double alphaRad) {
  const double ar = clamp(aspectRatio, bounded::kMinAspectRatio, bounded::kMaxAspectRatio);
  if (alphaRad <= k45) return fromNormalTangential(boundedLow(t, ar, alphaRad), alphaRad);
  return fromNormalTangential(highAlpha(boundedLow(t, ar, k45), ar, alphaRad), alphaRad);
}

}  // namespace

Coefficients evaluateCoefficients(const CoefficientTables& tables, CoefficientModel model, double aspectRatio,
                                  double alphaRad) {
  const double a = clamp(alphaRad, 0.0, kPi / 2.0);
  return model == CoefficientModel::Paper ? paperModel(tables, aspectRatio, a) : boundedModel(tables, aspectRatio, a);
}

double workingPoint(const CoefficientTables& tables, double alphaRad) {
  // Below the table's first angle (20°) r stays at r(20°), as in the original code.
  return interpolate(tables.workingPoint.alphaRad, tables.workingPoint.r, clamp(alphaRad, 0.0, kPi / 2.0));
}

namespace bounded {

double stallAngleRad(double aspectRatio) {
  // Torres & Mueller (2004), AIAA J. 42(5): flat-plate stall angle (deg) against AR.
  static constexpr std::array<std::pair<double, double>, 7> kPoints{
      {{0.5, 44.0}, {0.75, 37.0}, {1.0, 34.0}, {1.25, 22.0}, {1.5, 20.0}, {2.0, 18.0}, {3.0, 18.0}}};
  if (aspectRatio <= kPoints.front().first) return degToRad(kPoints.front().second);
  for (std::size_t i = 1; i < kPoints.size(); ++i) {
    if (aspectRatio <= kPoints[i].first) {
      const auto [a0, s0] = kPoints[i - 1];
      const auto [a1, s1] = kPoints[i];
      return degToRad(lerp(s0, s1, (aspectRatio - a0) / (a1 - a0)));
    }
  }
  return degToRad(kPoints.back().second);
}

double liftSlopePerRad(double aspectRatio) {
  // Helmbold's low-aspect-ratio lift slope (Lowry & Polhamus form).
  return 2.0 * kPi * aspectRatio / (2.0 + std::sqrt(aspectRatio * aspectRatio + 4.0));
}

double normalForceHighAlpha(double alphaRad, double aspectRatio) {
  // Hoerner's flat-plate normal force with Lindenburg's finite-AR correction (ECN-C--01-004).
  constexpr double kCd90 = 1.98;
  const double sa = std::sin(alphaRad);
  return kCd90 * (1.0 / (0.56 + 0.44 * sa) - 0.41 * (1.0 - std::exp(-17.0 / aspectRatio))) * sa;
}

}  // namespace bounded
}  // namespace tako::aero
