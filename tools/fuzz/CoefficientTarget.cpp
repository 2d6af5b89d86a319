// The coefficient-table target: the same CSV as a CL/CD table and as the working-point table.

#include "FuzzTargets.h"

#include "tako/aero/Coefficients.h"
#include "tako/core/Math.h"

#include <cmath>

namespace tako::fuzz {
namespace {

bool strictlyIncreasing(const std::vector<double>& a) {
  for (std::size_t i = 1; i < a.size(); ++i)
    if (!(a[i] > a[i - 1])) return false;
  return true;
}

const aero::CoefficientTables& shipped() {
  static const aero::CoefficientTables t = [] {
    auto loaded = aero::loadCoefficientTables();
    TAKO_FUZZ_CHECK(loaded.ok());
    return *loaded;
  }();
  return t;
}

// Both models over α ∈ [−10°, 100°] (clamped inside) and AR 0.1–5: finite everywhere.
void checkEvaluation(const aero::CoefficientTables& t) {
  for (int a = -10; a <= 100; a += 5) {
    for (double ar : {0.1, 0.68, 1.0, 1.48, 5.0}) {
      for (auto model : {aero::CoefficientModel::Paper, aero::CoefficientModel::Bounded}) {
        const aero::Coefficients c = aero::evaluateCoefficients(t, model, ar, degToRad(static_cast<double>(a)));
        TAKO_FUZZ_CHECK(std::isfinite(c.cl) && std::isfinite(c.cd));
      }
    }
    TAKO_FUZZ_CHECK(std::isfinite(aero::workingPoint(t, degToRad(static_cast<double>(a)))));
  }
}

}  // namespace

int coefficientTable(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("table.csv", data, size);
  auto lift = aero::loadLiftDragTable(path, 0.68);
  if (lift.ok()) {
    TAKO_FUZZ_CHECK(lift->alphaRad.size() >= 2 && lift->cl.size() == lift->alphaRad.size() &&
                    lift->cd.size() == lift->alphaRad.size());
    TAKO_FUZZ_CHECK(strictlyIncreasing(lift->alphaRad));
    for (std::size_t i = 0; i < lift->cl.size(); ++i)
      TAKO_FUZZ_CHECK(std::isfinite(lift->cl[i]) && std::isfinite(lift->cd[i]) && lift->cd[i] >= 0.0);
    aero::CoefficientTables t = shipped();
    t.lowAr = *lift;
    checkEvaluation(t);
  } else {
    TAKO_FUZZ_CHECK(!lift.error().describe().empty());
  }
  auto wp = aero::loadWorkingPointTable(path);
  if (wp.ok()) {
    TAKO_FUZZ_CHECK(wp->alphaRad.size() >= 2 && wp->r.size() == wp->alphaRad.size());
    TAKO_FUZZ_CHECK(strictlyIncreasing(wp->alphaRad));
    for (double r : wp->r) TAKO_FUZZ_CHECK(r >= 0.0 && r <= 1.0);
    aero::CoefficientTables t = shipped();
    t.workingPoint = *wp;
    checkEvaluation(t);
  } else {
    TAKO_FUZZ_CHECK(!wp.error().describe().empty());
  }
  return 0;
}

}  // namespace tako::fuzz
