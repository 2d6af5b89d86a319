// Does the aerodynamic model make a kite that flies? A rigid kite on a taut line,
// integrated at the simulation's 1 ms step, released with the asymmetric offsets
// STACK.md asks for (a symmetric start never excites the lateral modes). The line is
// test scaffolding, a stiff spring from the bridle to a fixed hand with no mass or
// drag; the physics module owns the real rope.

#include "TestSupport.h"

#include "tako/aero/Trim.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tako::aero {
namespace {

struct Flight {
  bool crashed = false;
  double elevationRad = 0.0;  // line elevation at the end
  double azimuthRad = 0.0;    // line azimuth at the end (0 = straight downwind)
  double tensionN = 0.0;
};

Flight fly(const KiteAero& k, double windMps, double azimuthDeg, double rollDeg, double seconds) {
  TrimConditions c;
  c.windSpeedMps = windMps;
  auto trim = findTrim(k, c);
  EXPECT_TRUE(trim.ok());
  const double m = k.massProperties().massKg;
  const Mat3 inertiaBody = k.massProperties().inertiaBodyKgM2;
  const Vec3 bridleBody = k.bridleBodyM();
  const double lineM = 10.0, stiffnessNPerM = 2000.0, dampingNsPerM = 2.0, dt = 1e-3;

  // Start on the trim's line angle, turned by the azimuth offset, rolled about the chord.
  const double el = trim->lineElevationRad, az = degToRad(azimuthDeg);
  Quat q = Quat(Eigen::AngleAxisd(-az, Vec3::UnitY())) * trimOrientation(trim->alphaRad) *
           Quat(Eigen::AngleAxisd(degToRad(rollDeg), Vec3::UnitY()));
  const Vec3 bridleStart = lineM * Vec3(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
  Vec3 x = bridleStart - q * bridleBody, v = Vec3::Zero(), w = Vec3::Zero();

  Flight out;
  const int steps = static_cast<int>(seconds / dt);
  for (int i = 0; i < steps; ++i) {
    KiteAeroState s;
    s.cgPositionWorldM = x;
    s.orientationWorldFromBody = q;
    s.velocityWorldMps = v;
    s.angularVelocityWorldRadps = w;
    const AeroLoads l = k.evaluate(s, Vec3(windMps, 0.0, 0.0), c.airDensityKgM3);
    const Vec3 rb = q * bridleBody, pb = x + rb, vb = v + w.cross(rb);
    const double d = pb.norm();
    const Vec3 u = pb / d;
    const double t = d > lineM ? std::max(0.0, stiffnessNPerM * (d - lineM) + dampingNsPerM * vb.dot(u)) : 0.0;
    const Vec3 lineForce = -t * u;
    const Vec3 f = l.forceWorldN + lineForce + Vec3(0.0, -m * c.gravityMps2, 0.0);
    const Vec3 tau = l.momentAboutCgWorldNm + rb.cross(lineForce);
    const Mat3 r = q.toRotationMatrix();
    const Mat3 iw = r * inertiaBody * r.transpose();
    // Semi-implicit Euler for the rigid body (Euler's equations in the world frame).
    v += f / m * dt;
    x += v * dt;
    w += iw.inverse() * (tau - w.cross(iw * w)) * dt;
    const double wn = w.norm();
    if (wn > 0.0) q = (Quat(Eigen::AngleAxisd(wn * dt, w / wn)) * q).normalized();
    if (pb.y() < 0.0) {
      out.crashed = true;
      return out;
    }
    out.elevationRad = std::asin(pb.y() / d);
    out.azimuthRad = std::atan2(pb.z(), pb.x());
    out.tensionN = t;
  }
  return out;
}

TEST(FlightStability, RectangleSettlesFromAzimuthAndRollOffsets) {
  const KiteAero k = test::kite("rectangle");
  for (double wind : {3.0, 6.0, 15.0}) {  // STACK.md: C = 0.2 flew from 3 to 15 m/s
    TrimConditions c;
    c.windSpeedMps = wind;
    auto trim = findTrim(k, c);
    ASSERT_TRUE(trim.ok());
    const Flight f = fly(k, wind, 10.0, 10.0, 30.0);
    ASSERT_FALSE(f.crashed) << wind;
    // Settled on the trim's line angle: within 0.5° (the oscillation's decay after 30 s,
    // measured below 0.1°) and 2 % of the tension (the line spring's stretch adds nothing at rest).
    EXPECT_NEAR(f.elevationRad, trim->lineElevationRad, degToRad(0.5)) << wind;
    EXPECT_NEAR(f.azimuthRad, 0.0, degToRad(0.5)) << wind;
    EXPECT_NEAR(f.tensionN, trim->tensionN, 0.02 * trim->tensionN) << wind;
  }
}

TEST(FlightStability, YakkoAndDiamondStayUp) {
  // The yakko settles like the rectangle; the light, flat-trimmed diamond keeps a slow
  // lateral wander of a few degrees but stays up and returns toward downwind.
  const Flight y = fly(test::kite("yakko"), 6.0, 10.0, 10.0, 30.0);
  ASSERT_FALSE(y.crashed);
  EXPECT_NEAR(y.azimuthRad, 0.0, degToRad(0.5));
  const Flight d = fly(test::kite("diamond"), 6.0, 10.0, 10.0, 60.0);
  ASSERT_FALSE(d.crashed);
  EXPECT_NEAR(d.azimuthRad, 0.0, degToRad(3.0));
  EXPECT_GT(d.elevationRad, degToRad(60.0));
}

TEST(FlightStability, WithoutYawDampingTheKiteSpiralsIn) {
  // STACK.md: the kite spirals in below C ≈ 0.06–0.08 even with a good working point.
  KiteDef def = test::kiteDef("rectangle");
  def.yawDamping = 0.0;
  auto k = KiteAero::create(def, test::tables());
  ASSERT_TRUE(k.ok());
  EXPECT_TRUE(fly(*k, 6.0, 10.0, 10.0, 30.0).crashed);
}

}  // namespace
}  // namespace tako::aero
