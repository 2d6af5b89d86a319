#include "TestSupport.h"

#include <cmath>
#include <vector>

namespace tako::aero {
namespace {

using test::tables;

double peakAlphaDeg(CoefficientModel m, double ar, double* peakCl = nullptr) {
  double best = -1.0, bestA = 0.0;
  for (int i = 0; i <= 900; ++i) {
    const double a = 0.1 * i;
    const double cl = evaluateCoefficients(tables(), m, ar, degToRad(a)).cl;
    if (cl > best) {
      best = cl;
      bestA = a;
    }
  }
  if (peakCl) *peakCl = best;
  return bestA;
}

TEST(Coefficients, TablesLoadWithTheirAspectRatios) {
  EXPECT_EQ(tables().lowAr.cl.size(), 46u);
  EXPECT_EQ(tables().highAr.cl.size(), 46u);
  EXPECT_DOUBLE_EQ(tables().lowAr.aspectRatio, 0.68);
  EXPECT_DOUBLE_EQ(tables().highAr.aspectRatio, 1.48);
  EXPECT_EQ(tables().workingPoint.r.size(), 71u);
}

TEST(Coefficients, ZeroAtZeroAlphaInBothModels) {
  for (auto m : {CoefficientModel::Paper, CoefficientModel::Bounded}) {
    for (double ar : {0.3, 0.68, 1.0, 1.48, 3.0}) {
      const auto c = evaluateCoefficients(tables(), m, ar, 0.0);
      EXPECT_EQ(c.cl, 0.0) << ar;
      EXPECT_EQ(c.cd, 0.0) << ar;
    }
  }
}

TEST(Coefficients, PeaksWhereTheTablesPeak) {
  // The data: 1.382978723 at 39° (AR 0.68) and 1.010638298 at 21° (AR 1.48). Bounds: the
  // figures are quoted to 3 decimals, the location to the table's 1° spacing.
  for (auto m : {CoefficientModel::Paper, CoefficientModel::Bounded}) {
    double cl = 0.0;
    EXPECT_NEAR(peakAlphaDeg(m, 0.68, &cl), 39.0, 0.5);
    EXPECT_NEAR(cl, 1.383, 5e-4);
    EXPECT_NEAR(peakAlphaDeg(m, 1.48, &cl), 21.0, 0.5);
    EXPECT_NEAR(cl, 1.011, 5e-4);
  }
}

TEST(Coefficients, EachTableComesBackExactlyAtItsOwnAspectRatio) {
  // The original code reversed the blend; here AR 0.68 must give the 0.68 table.
  for (auto m : {CoefficientModel::Paper, CoefficientModel::Bounded}) {
    for (const LiftDragTable* t : {&tables().lowAr, &tables().highAr}) {
      for (std::size_t i = 0; i < t->alphaRad.size(); ++i) {
        const auto c = evaluateCoefficients(tables(), m, t->aspectRatio, t->alphaRad[i]);
        // Bounded goes through CN/CT and back: exact to rounding (1e-12).
        EXPECT_NEAR(c.cl, t->cl[i], 1e-12) << t->aspectRatio << " " << i;
        EXPECT_NEAR(c.cd, t->cd[i], 1e-12) << t->aspectRatio << " " << i;
      }
    }
  }
}

TEST(Coefficients, BlendLiesBetweenTheTablesInsideTheRange) {
  for (auto m : {CoefficientModel::Paper, CoefficientModel::Bounded}) {
    for (double ar : {0.8, 1.0, 1.2, 1.4}) {
      for (int d = 0; d <= 45; ++d) {
        const double a = degToRad(d + 0.5 * (d < 45));
        const auto lo = evaluateCoefficients(tables(), m, 0.68, a);
        const auto hi = evaluateCoefficients(tables(), m, 1.48, a);
        const auto c = evaluateCoefficients(tables(), m, ar, a);
        EXPECT_GE(c.cl, std::min(lo.cl, hi.cl) - 1e-12);
        EXPECT_LE(c.cl, std::max(lo.cl, hi.cl) + 1e-12);
        EXPECT_GE(c.cd, std::min(lo.cd, hi.cd) - 1e-12);
        EXPECT_LE(c.cd, std::max(lo.cd, hi.cd) + 1e-12);
      }
      // And it moves toward the 1.48 table as AR grows (the blend's direction).
      const double a = degToRad(39.0);
      EXPECT_LT(evaluateCoefficients(tables(), m, ar + 0.05, a).cl, evaluateCoefficients(tables(), m, ar, a).cl);
    }
  }
}

TEST(Coefficients, WorkingPointTable) {
  // README: r stays at r(20°) = 0.2873 below 20°, rises monotonically to 0.5 at 90°.
  for (double d : {0.0, 5.0, 10.0, 19.9, 20.0}) EXPECT_NEAR(workingPoint(tables(), degToRad(d)), 0.2873, 1e-4);
  EXPECT_DOUBLE_EQ(workingPoint(tables(), kPi / 2.0), 0.5);
  double prev = 0.0;
  for (int i = 0; i <= 900; ++i) {
    const double r = workingPoint(tables(), degToRad(0.1 * i));
    EXPECT_GE(r, prev);
    prev = r;
  }
}

TEST(Coefficients, PaperModelDoublesDragFrom45To90) {
  // Wang's extension (Eq. 4): CD(90°) = CD(45°)·(1 − cos 180°) = 2·CD(45°); CL(90°) = 0.
  for (double ar : {0.68, 1.0, 1.48}) {
    const auto c45 = evaluateCoefficients(tables(), CoefficientModel::Paper, ar, kPi / 4.0);
    const auto c90 = evaluateCoefficients(tables(), CoefficientModel::Paper, ar, kPi / 2.0);
    EXPECT_NEAR(c90.cd, 2.0 * c45.cd, 1e-12);
    EXPECT_NEAR(c90.cl, 0.0, 1e-12);
    const auto c60 = evaluateCoefficients(tables(), CoefficientModel::Paper, ar, degToRad(60.0));
    EXPECT_NEAR(c60.cl, c45.cl * std::sin(degToRad(120.0)), 1e-12);
  }
  EXPECT_NEAR(evaluateCoefficients(tables(), CoefficientModel::Paper, 0.68, kPi / 2.0).cd, 2.38, 0.01);  // README
}

TEST(Coefficients, PaperModelClampsOutsideItsRange) {
  // Defined behaviour outside 0.68–1.48: the nearest table (the original extrapolated to CL < 0).
  for (int d = 0; d <= 90; d += 3) {
    const double a = degToRad(d);
    const auto c3 = evaluateCoefficients(tables(), CoefficientModel::Paper, 3.0, a);
    const auto c148 = evaluateCoefficients(tables(), CoefficientModel::Paper, 1.48, a);
    EXPECT_DOUBLE_EQ(c3.cl, c148.cl);
    EXPECT_GE(c3.cl, 0.0);
    const auto c02 = evaluateCoefficients(tables(), CoefficientModel::Paper, 0.2, a);
    EXPECT_DOUBLE_EQ(c02.cd, evaluateCoefficients(tables(), CoefficientModel::Paper, 0.68, a).cd);
  }
}

const std::vector<double> kAspectRatios{0.3, 0.5, 0.68, 0.9, 1.1, 1.3, 1.48, 2.0, 2.5, 3.0};

TEST(Coefficients, BoundedModelNormalForceAt90) {
  // Flat plates measure CN(90°) ≈ 1.17 at low AR (Hoerner/Lindenburg); the bound is [1.0, 1.3].
  for (double ar : kAspectRatios) {
    const auto c = evaluateCoefficients(tables(), CoefficientModel::Bounded, ar, kPi / 2.0);
    EXPECT_GE(c.cd, 1.0) << ar;
    EXPECT_LE(c.cd, 1.3) << ar;
    EXPECT_NEAR(c.cl, 0.0, 1e-12) << ar;
  }
}

TEST(Coefficients, BoundedModelForceStaysNormalToThePlate) {
  // Thin plate: CD/CL ≈ tan α. The seed tables obey |CD cos α − CL sin α| ≤ 0.04 (README);
  // the bounded model fades that residual to zero above 45°, so the same bound holds everywhere.
  for (double ar : kAspectRatios) {
    for (int i = 0; i <= 180; ++i) {
      const double a = degToRad(0.5 * i);
      const auto c = evaluateCoefficients(tables(), CoefficientModel::Bounded, ar, a);
      EXPECT_LE(std::abs(c.cd * std::cos(a) - c.cl * std::sin(a)), 0.04) << ar << " " << 0.5 * i;
      EXPECT_GE(c.cd, 0.0);
      EXPECT_GE(c.cl, -1e-12);
    }
  }
}

TEST(Coefficients, BoundedStallAngleFallsAsAspectRatioRises) {
  double prev = 90.0;
  for (double ar : kAspectRatios) {
    const double s = peakAlphaDeg(CoefficientModel::Bounded, ar);
    EXPECT_LE(s, prev + 1e-9) << ar;
    prev = s;
  }
  // Torres & Mueller: about 44° at AR 0.5 and 18° at AR 2–3; the stretch reproduces both to a degree.
  EXPECT_NEAR(peakAlphaDeg(CoefficientModel::Bounded, 0.5), 44.0, 1.0);
  EXPECT_NEAR(peakAlphaDeg(CoefficientModel::Bounded, 3.0), 18.0, 1.0);
}

TEST(Coefficients, BoundedModelIsContinuous) {
  // No jumps at 45° (table → extension) or at the range edges (tables → AR model):
  // a step of 1e-6 in α or AR moves the coefficients by less than 1e-4.
  for (double ar : kAspectRatios) {
    const auto a = evaluateCoefficients(tables(), CoefficientModel::Bounded, ar, kPi / 4.0 - 1e-6);
    const auto b = evaluateCoefficients(tables(), CoefficientModel::Bounded, ar, kPi / 4.0 + 1e-6);
    EXPECT_NEAR(a.cl, b.cl, 1e-4);
    EXPECT_NEAR(a.cd, b.cd, 1e-4);
  }
  for (double edge : {0.68, 1.48}) {
    for (int d = 0; d <= 90; d += 5) {
      const auto a = evaluateCoefficients(tables(), CoefficientModel::Bounded, edge - 1e-6, degToRad(d));
      const auto b = evaluateCoefficients(tables(), CoefficientModel::Bounded, edge + 1e-6, degToRad(d));
      EXPECT_NEAR(a.cl, b.cl, 1e-4) << edge << " " << d;
      EXPECT_NEAR(a.cd, b.cd, 1e-4) << edge << " " << d;
    }
  }
}

TEST(Coefficients, BoundedLiftSlopeFollowsHelmboldBelowTheTables) {
  // Below AR 0.68 the slope at small α scales with Helmbold's a(AR)/a(0.68).
  const double a = degToRad(2.0);
  const double ratio = evaluateCoefficients(tables(), CoefficientModel::Bounded, 0.4, a).cl /
                       evaluateCoefficients(tables(), CoefficientModel::Bounded, 0.68, a).cl;
  EXPECT_NEAR(ratio, bounded::liftSlopePerRad(0.4) / bounded::liftSlopePerRad(0.68), 0.02);
  EXPECT_NEAR(bounded::liftSlopePerRad(0.68), 1.04, 0.01);  // README's figures
  EXPECT_NEAR(bounded::liftSlopePerRad(1.48), 2.07, 0.01);
  EXPECT_NEAR(bounded::normalForceHighAlpha(kPi / 2.0, 1.0), 1.17, 0.01);
}

}  // namespace
}  // namespace tako::aero
