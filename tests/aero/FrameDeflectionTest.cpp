#include "TestSupport.h"

#include "tako/aero/FrameDeflection.h"

#include <cmath>

namespace tako::aero {
namespace {

FrameDeflection rectangleFrame() {
  const KiteDef def = test::kiteDef("rectangle");
  return FrameDeflection(def, computeMassProperties(def));
}

TEST(FrameDeflection, ZeroTensionZeroBow) {
  FrameDeflection f = rectangleFrame();
  f.update(0.0);
  EXPECT_TRUE(f.hasBowSpar());
  EXPECT_EQ(f.centreDeflectionM(), 0.0);
  EXPECT_EQ(f.areaFactor(), 1.0);
  for (const Vec3& o : f.bowOffsetsBodyM()) EXPECT_EQ(o, Vec3::Zero());
  f.update(-5.0);  // a slack line pushes nothing
  EXPECT_EQ(f.centreDeflectionM(), 0.0);
}

TEST(FrameDeflection, BowIsLinearInTensionPerEquation6) {
  FrameDeflection f = rectangleFrame();
  // I = a·h³/12 for the 0.016 m bamboo square, E = 1 GPa, l = 0.8 m.
  const double ei = 1e9 * 0.016 * std::pow(0.016, 3) / 12.0;
  EXPECT_NEAR(f.bendingStiffnessNm2(), ei, 1e-9);
  f.update(10.0);
  const double d10 = f.centreDeflectionM();
  EXPECT_NEAR(d10, 10.0 * std::pow(0.8, 3) / (48.0 * ei), 1e-15);
  const double atQuarter = f.deflectionM(0.2);
  // Eq. 6 at x = l/4: (l/2)(l² + l²/2 − l²/8) = (11/16)·l³.
  EXPECT_NEAR(atQuarter, 10.0 / (48.0 * ei) * 0.4 * (0.64 + 0.32 - 0.08), 1e-15);
  EXPECT_EQ(f.deflectionM(0.4), 0.0);  // the tips are the supports
  f.update(20.0);
  EXPECT_NEAR(f.centreDeflectionM(), 2.0 * d10, 1e-15);
  EXPECT_NEAR(f.deflectionM(0.2), 2.0 * atQuarter, 1e-15);
}

TEST(FrameDeflection, AreaShrinksAsTheBowGrows) {
  FrameDeflection f = rectangleFrame();
  double prev = 1.0;
  for (double p : {5.0, 10.0, 20.0, 40.0, 80.0}) {
    f.update(p);
    EXPECT_LT(f.areaFactor(), prev) << p;
    EXPECT_GT(f.areaFactor(), 0.5);
    prev = f.areaFactor();
  }
}

TEST(FrameDeflection, BentSparKeepsItsLength) {
  // The sail is scaled so that the frame keeps its length (§3.6): the bent grid row
  // through the spar has the spar's length (polyline of 13 points; the bound is the
  // chord-vs-arc error of that sampling, below 1e-4 m for this bow).
  FrameDeflection f = rectangleFrame();
  f.update(40.0);
  const int n = f.gridPoints();
  ASSERT_EQ(n, 13);
  ASSERT_EQ(f.bowOffsetsBodyM().size(), 169u);
  double len = 0.0;
  for (int ix = 0; ix + 1 < n; ++ix) {
    const Vec3 a = f.gridPointFlatBodyM(ix, 0) + f.bowOffsetsBodyM()[static_cast<std::size_t>(ix)];
    const Vec3 b = f.gridPointFlatBodyM(ix + 1, 0) + f.bowOffsetsBodyM()[static_cast<std::size_t>(ix + 1)];
    len += (b - a).norm();
  }
  EXPECT_NEAR(len, 0.8, 1e-4);
  // The centre stays, the tips go leeward (−z) and inward; l′ = the tips' distance.
  const auto& o = f.bowOffsetsBodyM();
  EXPECT_NEAR(o[6].norm(), 0.0, 1e-15);
  EXPECT_LT(o[0].z(), 0.0);
  EXPECT_GT(o[0].x(), 0.0);
  EXPECT_NEAR(f.projectedSpanM(), 0.8 + o[12].x() - o[0].x(), 1e-12);
  EXPECT_NEAR(f.areaFactor(), f.projectedSpanM() / 0.8, 1e-15);
}

TEST(FrameDeflection, NoBowSparMeansNoBow) {
  KiteDef def = test::kiteDef("rectangle");
  def.frame.bowSpar = -1;
  FrameDeflection f(def, computeMassProperties(def));
  f.update(30.0);
  EXPECT_FALSE(f.hasBowSpar());
  EXPECT_EQ(f.areaFactor(), 1.0);
  EXPECT_EQ(f.centreDeflectionM(), 0.0);
}

}  // namespace
}  // namespace tako::aero
