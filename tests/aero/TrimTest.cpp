#include "TestSupport.h"

#include "tako/aero/Trim.h"

#include <algorithm>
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

namespace tako::aero {
namespace {

// One degree of freedom: the kite pivots about a fixed bridle in the vertical plane,
// α'' = M(α, α')/I_bridle, semi-implicit Euler at 1 ms (the simulation's step).
// Returns the largest |α − trim| (rad) over the last second of `seconds`.
double residualSwing(const KiteAero& k, double trimRad, double startOffsetRad, double seconds, bool withRotation) {
  const TrimConditions c;
  const Vec3 bridleBody = k.bridleBodyM();
  const double m = k.massProperties().massKg;
  const double inertia = k.massProperties().inertiaBodyKgM2(0, 0) +
                         m * (bridleBody.y() * bridleBody.y() + bridleBody.z() * bridleBody.z());
  double alpha = trimRad + startOffsetRad, rate = 0.0, worst = 0.0;
  const double dt = 1e-3;
  const int steps = static_cast<int>(seconds / dt);
  for (int i = 0; i < steps; ++i) {
    KiteAeroState s;
    s.orientationWorldFromBody = trimOrientation(alpha);
    const Vec3 cgFromBridle = -(s.orientationWorldFromBody * bridleBody);
    // Raising α is a rotation about −x_body = −Z_world.
    const Vec3 omega = withRotation ? Vec3(0.0, 0.0, -rate) : Vec3::Zero();
    s.angularVelocityWorldRadps = omega;
    s.velocityWorldMps = omega.cross(cgFromBridle);
    const AeroLoads l = k.evaluate(s, Vec3(c.windSpeedMps, 0.0, 0.0), c.airDensityKgM3);
    const Vec3 weight(0.0, -m * c.gravityMps2, 0.0);
    const double moment = -(l.momentAboutCgWorldNm + cgFromBridle.cross(l.forceWorldN + weight)).z();
    rate += moment / inertia * dt;
    alpha += rate * dt;
    if (i * dt >= seconds - 1.0) worst = std::max(worst, std::abs(alpha - trimRad));
  }
  return worst;
}

TEST(Trim, ReleasedOffTrimTheRectangleSettlesBecauseRotationIsDamped) {
  // STACK.md: with v + ω × r per element the plate's pitch is damped; without it
  // (ω left out of the airflow, as in the original) the swing does not die out.
  const KiteAero k = test::kite("rectangle");
  auto t = findTrim(k, {});
  ASSERT_TRUE(t.ok());
  const double start = degToRad(10.0);
  const double damped = residualSwing(k, t->alphaRad, start, 5.0, true);
  const double undamped = residualSwing(k, t->alphaRad, start, 5.0, false);
  // Settled: within 0.5° after 4–5 s (the rate of decay comes from the physics, not a
  // tuned constant); the undamped swing keeps most of its 10° amplitude.
  EXPECT_LT(damped, degToRad(0.5));
  EXPECT_GT(undamped, degToRad(5.0));
}

}  // namespace
}  // namespace tako::aero
