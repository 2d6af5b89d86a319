#include "TestSupport.h"

#include "tako/aero/Trim.h"

#include <cmath>
#include <iostream>

namespace tako::aero {
namespace {

TEST(Trim, RectangleHasARestoringPitchMomentAroundItsTrim) {
  const KiteAero k = test::kite("rectangle");
  const TrimConditions c;  // 6 m/s, 1.21 kg/m³, 9.8 m/s²
  auto t = findTrim(k, c);
  ASSERT_TRUE(t.ok()) << t.error().describe();
  // The moment about the bridle changes sign at trim, from raising α to lowering it.
  EXPECT_GT(pitchMomentAboutBridleNm(k, t->alphaRad - degToRad(3.0), c), 0.0);
  EXPECT_LT(pitchMomentAboutBridleNm(k, t->alphaRad + degToRad(3.0), c), 0.0);
  EXPECT_NEAR(pitchMomentAboutBridleNm(k, t->alphaRad, c), 0.0, 1e-9);
  EXPECT_LT(t->pitchStiffnessNmPerRad, 0.0);
  // STACK.md's prototype (same plate, bridle and tables, a 30 m line of 1 g/m, no tails
  // in its equilibrium) trimmed at α 23.0°, 18.6 N, 64.0°. The line's own weight and
  // drag are not in this massless-line trim: allow ±2°, ±2 N, ±5°.
  EXPECT_NEAR(radToDeg(t->alphaRad), 23.0, 2.0);
  EXPECT_NEAR(t->tensionN, 18.6, 2.0);
  EXPECT_NEAR(radToDeg(t->lineElevationRad), 64.0, 5.0);
}

TEST(Trim, ForceBalanceHoldsAtTrim) {
  const KiteAero k = test::kite("rectangle");
  auto t = findTrim(k, {});
  ASSERT_TRUE(t.ok());
  const Vec3 weight(0.0, -k.massProperties().massKg * 9.8, 0.0);
  const Vec3 pull = t->aeroForceWorldN + weight;
  EXPECT_NEAR(pull.norm(), t->tensionN, 1e-12);
  EXPECT_NEAR(std::atan2(pull.y(), pull.x()), t->lineElevationRad, 1e-12);
}

TEST(Trim, AllShippedKitesTrim) {
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero k = test::kite(name);
    auto t = findTrim(k, {});
    ASSERT_TRUE(t.ok()) << name << ": " << t.error().describe();
    std::cout << name << ": trim alpha " << radToDeg(t->alphaRad) << " deg, tension " << t->tensionN
              << " N, line elevation " << radToDeg(t->lineElevationRad) << " deg\n";
    EXPECT_GT(t->tensionN, 1.0) << name;
    EXPECT_GT(t->lineElevationRad, degToRad(30.0)) << name;
  }
}

TEST(Trim, BridleBehindTheWorkingPointCannotTrim) {
  // With the bridle at mid-chord the working point (r ≤ 0.5) is always ahead of it:
  // the moment only ever raises α, there is no restoring trim — the kite cannot fly.
  KiteDef def = test::kiteDef("rectangle");
  def.bridleM = Vec3(0.0, -0.1, 0.0);
  auto k = KiteAero::create(def, test::tables());
  ASSERT_TRUE(k.ok());
  EXPECT_FALSE(findTrim(*k, {}).ok());
}

}  // namespace
}  // namespace tako::aero
