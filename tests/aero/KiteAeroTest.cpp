#include "TestSupport.h"

#include "tako/aero/AeroDebugDraw.h"
#include "tako/aero/Trim.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tako::aero {
namespace {

using test::kite;

constexpr double kRho = 1.21;

KiteAeroState at(const Quat& q, const Vec3& v = Vec3::Zero(), const Vec3& w = Vec3::Zero()) {
  KiteAeroState s;
  s.orientationWorldFromBody = q;
  s.cgPositionWorldM = Vec3(3.0, 20.0, -1.0);
  s.velocityWorldMps = v;
  s.angularVelocityWorldRadps = w;
  return s;
}

// A generic attitude: trimmed at 25°, yawed 20° about world up and rolled 15° about body y.
Quat generic() {
  return Quat(Eigen::AngleAxisd(degToRad(20.0), Vec3::UnitY())) * trimOrientation(degToRad(25.0)) *
         Quat(Eigen::AngleAxisd(degToRad(15.0), Vec3::UnitY()));
}

TEST(KiteAero, EdgeOnPlateHasNoLiftAndTinyDrag) {
  // α = 0 in every element: CL(0) = CD(0) = 0 (the tables carry no skin friction).
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero k = kite(name);
    for (const Vec3& wind : {Vec3(6, 0, 0), Vec3(0, 6, 0), Vec3(4, 4, 0)}) {
      const AeroLoads l = k.evaluate(at(Quat::Identity()), wind, kRho);  // body z = world z ⟂ wind
      EXPECT_LT(l.forceWorldN.norm(), 1e-9) << name;
    }
  }
}

TEST(KiteAero, FaceOnPlateHasOnlyDrag) {
  for (auto model : {CoefficientModel::Paper, CoefficientModel::Bounded}) {
    for (const std::string name : {"rectangle", "diamond", "yakko"}) {
      const KiteAero k = kite(name, model);
      const double u = 7.0;
      // Wind blowing onto the windward face: along −z of the body (body z = world z here).
      const AeroLoads l = k.evaluate(at(Quat::Identity()), Vec3(0, 0, -u), kRho);
      const double expected = 0.5 * kRho * k.coefficientsAt(kPi / 2.0).cd * k.sailAreaM2() * u * u;
      EXPECT_NEAR(l.forceWorldN.z(), -expected, 1e-9 * expected) << name;
      EXPECT_LT(l.forceWorldN.head<2>().norm(), 1e-9 * expected) << name;
      const double direct = evaluateCoefficients(test::tables(), model, k.aspectRatio(), kPi / 2.0).cd;
      EXPECT_NEAR(k.coefficientsAt(kPi / 2.0).cd, direct, 1e-12);
      // A symmetric kite face-on has no moment about its CG in the lateral axes.
      if (name != "yakko") {
        EXPECT_LT(l.momentAboutCgWorldNm.norm(), 1e-9 * expected);
      }
    }
  }
}

TEST(KiteAero, ForcesScaleWithTheSquareOfTheAirspeed) {
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero k = kite(name);
    const Vec3 w(5.0, 1.0, 0.5);
    const AeroLoads a = k.evaluate(at(generic()), w, kRho);
    const AeroLoads b = k.evaluate(at(generic()), 2.0 * w, kRho);
    EXPECT_NEAR((b.forceWorldN - 4.0 * a.forceWorldN).norm(), 0.0, 1e-12 * b.forceWorldN.norm()) << name;
    EXPECT_NEAR((b.momentAboutCgWorldNm - 4.0 * a.momentAboutCgWorldNm).norm(), 0.0,
                1e-12 * b.momentAboutCgWorldNm.norm() + 1e-15)
        << name;
    EXPECT_GT(a.forceWorldN.norm(), 1.0);
  }
}

TEST(KiteAero, MirroredKiteGivesMirroredLoads) {
  // Mirror in the world plane z = 0 (which holds the wind), and the kite left–right
  // (body x → −x): forces mirror as vectors, moments and rates as pseudovectors.
  const Mat3 m = Vec3(1, 1, -1).asDiagonal();
  const Mat3 p = Vec3(-1, 1, 1).asDiagonal();
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero k = kite(name);
    const Mat3 r = generic().toRotationMatrix();
    const Vec3 v(0.5, -0.3, 1.2), w(0.4, -0.7, 0.9), wind(6.0, 0.5, 0.0);
    const AeroLoads a = k.evaluate(at(Quat(r), v, w), wind, kRho);
    const Quat rm(Mat3(m * r * p));
    const AeroLoads b = k.evaluate(at(rm, m * v, -(m * w)), m * wind, kRho);
    EXPECT_NEAR((b.forceWorldN - m * a.forceWorldN).norm(), 0.0, 1e-10) << name;
    EXPECT_NEAR((b.momentAboutCgWorldNm + m * a.momentAboutCgWorldNm).norm(), 0.0, 1e-10) << name;
    EXPECT_GT(a.momentAboutCgWorldNm.norm(), 0.01) << name;
  }
}

TEST(KiteAero, MomentIsTheSumOfRCrossFOverElements) {
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero k = kite(name);
    const KiteAeroState s = at(generic(), Vec3(0.3, 0.1, -0.2));
    std::vector<Vec3> winds(k.elementCount(), Vec3(6.0, 0.3, 0.2));
    std::vector<ElementDiagnostics> diag;
    const AeroLoads l = k.evaluateWithDiagnostics(s, winds, kRho, diag);
    ASSERT_EQ(diag.size(), k.elementCount());
    const Mat3 r = s.orientationWorldFromBody.toRotationMatrix();
    Vec3 f = Vec3::Zero(), mBody = Vec3::Zero();
    for (const auto& d : diag) {
      f += d.forceWeight * d.forceWorldN;
      // r × F about the CG, taken per body axis with the element's set weights (docs/aero.md).
      const Vec3 rxf = (d.workingPointWorldM - s.cgPositionWorldM).cross(d.forceWorldN);
      mBody += d.momentWeightBody.cwiseProduct(r.transpose() * rxf);
      EXPECT_NEAR((d.workingPointWorldM - s.cgPositionWorldM - r * d.workingPointBodyM).norm(), 0.0, 1e-12);
    }
    EXPECT_NEAR((f - l.forceWorldN).norm(), 0.0, 1e-12 * f.norm()) << name;
    EXPECT_NEAR((r * mBody - l.momentAboutCgWorldNm).norm(), 0.0, 1e-12 * f.norm()) << name;
    // The batched hot path and the scalar diagnostic path implement the rules twice;
    // they agree to rounding (summation order differs: 1e-12 of the force).
    const AeroLoads hot = k.evaluate(s, winds, kRho);
    EXPECT_NEAR((hot.forceWorldN - l.forceWorldN).norm(), 0.0, 1e-12 * f.norm()) << name;
    EXPECT_NEAR((hot.momentAboutCgWorldNm - l.momentAboutCgWorldNm).norm(), 0.0, 1e-12 * f.norm()) << name;
  }
  // With one set (the rectangle) the weights are all 1: the plain Σ r × F.
  const KiteAero rect = kite("rectangle");
  std::vector<ElementDiagnostics> diag;
  std::vector<Vec3> winds(rect.elementCount(), Vec3(6.0, 0.0, 0.0));
  const KiteAeroState s = at(generic());
  const AeroLoads l = rect.evaluateWithDiagnostics(s, winds, kRho, diag);
  Vec3 m = Vec3::Zero();
  for (const auto& d : diag) {
    EXPECT_EQ(d.momentWeightBody, Vec3::Ones());
    m += (d.workingPointWorldM - s.cgPositionWorldM).cross(d.forceWorldN);
  }
  EXPECT_NEAR((m - l.momentAboutCgWorldNm).norm(), 0.0, 1e-12);
}

TEST(KiteAero, WorkingPointSitsRAlongTheChordFromTheEdgeTheAirReaches) {
  // At trim attitude the flow comes over the top edge: the working point of a single
  // plate is r(α)·c below it (r = 0.2873 for α ≤ 20°).
  KiteDef def = test::kiteDef("rectangle");
  def.pitchSet[0].cellsX = def.pitchSet[0].cellsY = 1;
  auto k = KiteAero::create(def, test::tables());
  ASSERT_TRUE(k.ok());
  std::vector<ElementDiagnostics> diag;
  const std::vector<Vec3> wind{Vec3(6, 0, 0)};
  for (double deg : {10.0, 30.0, 60.0}) {
    (void)k->evaluateWithDiagnostics(at(trimOrientation(degToRad(deg))), wind, kRho, diag);
    const double r = k->workingPointAt(degToRad(deg));
    EXPECT_NEAR(diag[0].workingPointBodyM.y(), 0.6 - r * 1.2, 1e-12) << deg;
    EXPECT_NEAR(diag[0].alphaRad, degToRad(deg), 1e-12);
    EXPECT_NEAR(diag[0].workingPointBodyM.x(), 0.0, 1e-12);  // no spanwise flow: α_roll = 90°, r = 0.5
  }
  // Turned round (flow from the bottom edge), the working point mirrors.
  const Quat flipped = trimOrientation(degToRad(30.0)) * Quat(Eigen::AngleAxisd(kPi, Vec3::UnitZ()));
  (void)k->evaluateWithDiagnostics(at(flipped), wind, kRho, diag);
  EXPECT_NEAR(diag[0].workingPointBodyM.y(), -(0.6 - k->workingPointAt(degToRad(30.0)) * 1.2), 1e-12);
}

TEST(KiteAero, SplittingTheSameOutlineBarelyChangesTheForce) {
  // One 0.8 × 1.2 plate against the same plate as 2 × 3 rectangles. In uniform flow
  // the force is identical (each element sees the same α); with rotation, splitting
  // only changes how the linear variation of ω × r is sampled, a second-order effect
  // of ω·c/|U| ≈ 0.1 here: bound 2 % of the force.
  KiteDef one = test::kiteDef("rectangle");
  one.pitchSet[0].cellsX = one.pitchSet[0].cellsY = 1;
  KiteDef six = one;
  six.pitchSet.clear();
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 2; ++ix)
      six.pitchSet.push_back({Vec2(-0.2 + 0.4 * ix, -0.4 + 0.4 * iy), Vec2(0.4, 0.4), 1, 1});
  auto a = KiteAero::create(one, test::tables());
  auto b = KiteAero::create(six, test::tables());
  ASSERT_TRUE(a.ok() && b.ok());
  const Vec3 wind(6.0, 0.0, 0.0);
  const AeroLoads fa = a->evaluate(at(generic()), wind, kRho);
  const AeroLoads fb = b->evaluate(at(generic()), wind, kRho);
  EXPECT_NEAR((fa.forceWorldN - fb.forceWorldN).norm(), 0.0, 1e-12 * fa.forceWorldN.norm());
  const Vec3 w(0.5, 0.3, 0.2);
  const AeroLoads ra = a->evaluate(at(generic(), Vec3::Zero(), w), wind, kRho);
  const AeroLoads rb = b->evaluate(at(generic(), Vec3::Zero(), w), wind, kRho);
  EXPECT_LT((ra.forceWorldN - rb.forceWorldN).norm(), 0.02 * ra.forceWorldN.norm());
}

TEST(KiteAero, RotationIsDamped) {
  // v + ω × r per element: a pitch or roll rate meets a moment against it (STACK.md:
  // without this the plate flips in 0.25 s).
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero k = kite(name);
    const Quat q = trimOrientation(degToRad(25.0));
    const Mat3 r = q.toRotationMatrix();
    const Vec3 wind(6.0, 0.0, 0.0);
    const Vec3 m0 = r.transpose() * k.evaluate(at(q), wind, kRho).momentAboutCgWorldNm;
    for (int axis = 0; axis < 3; ++axis) {
      const Vec3 wBody = 0.5 * Vec3::Unit(axis);
      const Vec3 m1 = r.transpose() * k.evaluate(at(q, Vec3::Zero(), r * wBody), wind, kRho).momentAboutCgWorldNm;
      EXPECT_LT((m1 - m0)[axis], 0.0) << name << " axis " << axis;
    }
  }
}

TEST(KiteAero, YawDampingFollowsTheFormula) {
  // τ = −C·½ρ|U|·S·c²·(ω·n)·n, with |U| the mean airspeed over the elements.
  const KiteAero k = kite("rectangle");
  const Quat q = trimOrientation(degToRad(25.0));
  const Vec3 n = q * Vec3::UnitZ();
  const AeroLoads l = k.evaluate(at(q, Vec3::Zero(), 0.8 * n), Vec3(6, 0, 0), kRho);
  const double c = k.chordM();
  const double expected = -0.2 * 0.5 * kRho * l.meanAirspeedMps * k.sailAreaM2() * c * c * 0.8;
  EXPECT_NEAR(l.yawDampingWorldNm.dot(n), expected, 1e-12);
  EXPECT_NEAR((l.yawDampingWorldNm - l.yawDampingWorldNm.dot(n) * n).norm(), 0.0, 1e-12);
}

TEST(KiteAero, AreaFactorScalesTheLoads) {
  const KiteAero k = kite("diamond");
  KiteAeroState s = at(generic());
  const AeroLoads a = k.evaluate(s, Vec3(6, 0, 0), kRho);
  s.areaFactor = 0.9;
  const AeroLoads b = k.evaluate(s, Vec3(6, 0, 0), kRho);
  EXPECT_NEAR((b.forceWorldN - 0.9 * a.forceWorldN).norm(), 0.0, 1e-12);
}

TEST(KiteAero, PerElementWindIsUsed) {
  // Wind on one half only gives a moment a uniform wind does not.
  const KiteAero k = kite("rectangle");
  std::vector<Vec3> winds;
  for (const Vec3& p : k.elementPointsBody()) winds.push_back(p.x() > 0 ? Vec3(6, 0, 0) : Vec3(3, 0, 0));
  const Quat q = trimOrientation(degToRad(25.0));
  const AeroLoads l = k.evaluate(at(q), winds, kRho);
  const AeroLoads u = k.evaluate(at(q), Vec3(6, 0, 0), kRho);
  EXPECT_GT(std::abs((l.momentAboutCgWorldNm - u.momentAboutCgWorldNm).dot(q * Vec3::UnitY())), 0.01);
  // A uniform wind and the same wind given per element are the same loads (rounding only).
  for (const std::string name : {"rectangle", "diamond", "yakko"}) {
    const KiteAero kk = kite(name);
    const Vec3 wind(5.5, 0.4, -0.3);
    const std::vector<Vec3> same(kk.elementCount(), wind);
    const KiteAeroState s = at(generic(), Vec3(0.2, 0.1, 0.3), Vec3(0.3, -0.2, 0.4));
    const AeroLoads a = kk.evaluate(s, wind, kRho);
    const AeroLoads b = kk.evaluate(s, same, kRho);
    EXPECT_NEAR((a.forceWorldN - b.forceWorldN).norm(), 0.0, 1e-12 * a.forceWorldN.norm()) << name;
    EXPECT_NEAR((a.momentAboutCgWorldNm - b.momentAboutCgWorldNm).norm(), 0.0, 1e-12 * a.forceWorldN.norm()) << name;
  }
}

TEST(KiteAero, NonFiniteStateGivesNonFiniteLoadsWithoutCrashing) {
  // The simulation reports NaN as a status (STYLE.md); aero must pass it on, not crash.
  const KiteAero k = kite("diamond");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const AeroLoads a = k.evaluate(at(generic(), Vec3(nan, 0, 0)), Vec3(6, 0, 0), kRho);
  EXPECT_FALSE(allFinite(a.forceWorldN));
  std::vector<ElementDiagnostics> diag;
  const std::vector<Vec3> winds(k.elementCount(), Vec3(nan, 0.0, 0.0));
  const AeroLoads b = k.evaluateWithDiagnostics(at(generic()), winds, kRho, diag);
  EXPECT_FALSE(allFinite(b.forceWorldN));
}

TEST(KiteAero, StillAirAndNonFiniteFreeOutput) {
  // No relative airflow anywhere: no load, and no NaN from the 0/0 of the angle.
  const KiteAero k = kite("diamond");
  const AeroLoads l = k.evaluate(at(generic()), Vec3::Zero(), kRho);
  EXPECT_EQ(l.forceWorldN, Vec3::Zero());
  EXPECT_EQ(l.momentAboutCgWorldNm, Vec3::Zero());
  // Flow exactly along one body axis (degenerate projections) stays finite.
  for (int axis = 0; axis < 3; ++axis) {
    const AeroLoads a = k.evaluate(at(Quat::Identity()), 6.0 * Vec3::Unit(axis), kRho);
    EXPECT_TRUE(allFinite(a.forceWorldN) && allFinite(a.momentAboutCgWorldNm)) << axis;
  }
}

}  // namespace
}  // namespace tako::aero

namespace tako::aero {
namespace {

TEST(AeroDebugDraw, OneArrowPerElementAtItsWorkingPoint) {
  const KiteAero k = test::kite("diamond");
  KiteAeroState s;
  s.cgPositionWorldM = Vec3(1, 10, 2);
  s.orientationWorldFromBody = trimOrientation(degToRad(25.0));
  std::vector<ElementDiagnostics> diag;
  const std::vector<Vec3> winds(k.elementCount(), Vec3(6, 0, 0));
  (void)k.evaluateWithDiagnostics(s, winds, 1.21, diag);
  DebugDrawQueue q;
  drawAeroDiagnostics(diag, s, q, {0.1, 0.05});
  q.publish();
  const DebugFrame f = q.published();
  ASSERT_EQ(f.arrows.size(), 2 * k.elementCount());
  ASSERT_EQ(f.labels.size(), k.elementCount());
  EXPECT_EQ(f.arrows[0].channel, "aero.forces");
  EXPECT_NEAR((f.arrows[0].origin - diag[0].workingPointWorldM).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.arrows[0].vector - 0.1 * diag[0].forceWorldN).norm(), 0.0, 1e-12);
  EXPECT_EQ(f.arrows[1].channel, "aero.airflow");
  EXPECT_NEAR((f.arrows[1].vector - Vec3(0.3, 0, 0)).norm(), 0.0, 1e-12);  // still kite: U = wind
  EXPECT_EQ(f.labels[0].text, "25.0°");
}

}  // namespace
}  // namespace tako::aero
