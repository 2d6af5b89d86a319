#include "QuasiStatic.h"

#include <cmath>
#include <vector>

namespace tako::sim::test {
namespace {

struct Vec2d {
  double x = 0, y = 0;
};
Vec2d operator+(Vec2d a, Vec2d b) { return {a.x + b.x, a.y + b.y}; }
Vec2d operator-(Vec2d a, Vec2d b) { return {a.x - b.x, a.y - b.y}; }
Vec2d operator*(double s, Vec2d a) { return {s * a.x, s * a.y}; }
double cross(Vec2d a, Vec2d b) { return a.x * b.y - a.y * b.x; }
double norm(Vec2d a) { return std::hypot(a.x, a.y); }

struct KiteForces {
  Vec2d external;       // aero + gravity + tails (N), x downwind, y up
  double momentAlpha;   // moment about the bridle that raises α (N·m)
};

// Forces on the kite at angle of attack α in a horizontal wind U (+x), with the
// bridle at the origin. The sail's top edge is upwind: chord (bottom → top)
// c = (−cos α, sin α); windward normal n = (−sin α, −cos α).
KiteForces kiteForces(const QuasiStaticInput& in, double alpha, double windMps) {
  const aero::KiteDef& def = *in.kite;
  const aero::Outline outline = aero::outlineOf(def);
  const double b = outline.widthM(), c = outline.heightM();
  const double area = b * c;
  const aero::KiteMassProperties mass = aero::computeMassProperties(def);
  const Vec2d chord{-std::cos(alpha), std::sin(alpha)};
  const Vec2d normal{-std::sin(alpha), -std::cos(alpha)};
  const double centreY = 0.5 * (outline.minM.y() + outline.maxM.y());
  // A file-frame point (chordwise y, normal z) relative to the bridle, in the plane.
  auto place = [&](double yFile, double zFile) {
    return (yFile - def.bridleM.y()) * chord + (zFile - def.bridleM.z()) * normal;
  };

  // Aerodynamic force: drag along the wind, lift across it (upward), at r(α)·c from the top edge.
  const aero::Coefficients k =
      aero::evaluateCoefficients(*in.tables, in.model, aero::effectiveAspectRatio(def), alpha);
  const double q = 0.5 * in.airDensityKgM3 * windMps * windMps;
  const Vec2d aero{q * area * k.cd, q * area * k.cl};
  const double r = aero::workingPoint(*in.tables, alpha);
  const Vec2d aeroPoint = place(outline.maxM.y() - r * c, 0.0);
  (void)centreY;

  const Vec2d weight{0.0, -mass.massKg * in.gravityMps2};
  const Vec2d cgPoint = place(mass.cgM.y(), mass.cgM.z());

  KiteForces out;
  out.external = aero + weight;
  double momentZ = cross(aeroPoint, aero) + cross(cgPoint, weight);
  for (const aero::TailDef& tail : def.tails) {
    // A ribbon streaming downwind: tangential friction on its area, and its weight.
    const Vec2d tailForce{q * tail.tangentialCf * tail.widthM * tail.lengthM, -tail.massKg * in.gravityMps2};
    const Vec2d point = place(tail.attachM.y(), 0.0);
    out.external = out.external + tailForce;
    momentZ += cross(point, tailForce);
  }
  // Raising α turns the chord clockwise (dc/dα = (sin α, cos α)), so the moment that
  // raises α is the clockwise one.
  out.momentAlpha = -momentZ;
  return out;
}

// The stable trim: where the α-raising moment crosses zero from + to −.
Result<double> trimAlpha(const QuasiStaticInput& in, double windMps) {
  const double step = degToRad(0.25);
  double prevAlpha = degToRad(0.5);
  double prev = kiteForces(in, prevAlpha, windMps).momentAlpha;
  for (double alpha = prevAlpha + step; alpha < degToRad(89.5); alpha += step) {
    const double m = kiteForces(in, alpha, windMps).momentAlpha;
    if (prev > 0.0 && m <= 0.0) {
      double lo = prevAlpha, hi = alpha;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (kiteForces(in, mid, windMps).momentAlpha > 0.0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    prev = m;
    prevAlpha = alpha;
  }
  return makeError("", "", "no stable trim between 0.5 and 89.5 degrees");
}

}  // namespace

Result<QuasiStaticResult> solveQuasiStatic(const QuasiStaticInput& in) {
  const aero::KiteDef& def = *in.kite;
  const double lambda = def.line.massPerMKg;
  const double handY = in.groundHeightM + in.handHeightM;
  double kiteY = handY + 0.7 * in.lineLengthM;  // a first guess; refined below
  QuasiStaticResult out;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double windKite = in.windSpeedAt(kiteY);
    auto alpha = trimAlpha(in, windKite);
    if (!alpha.ok()) return alpha.error();
    const KiteForces f = kiteForces(in, *alpha, windKite);
    // The line pulls the kite with −(everything else on it).
    Vec2d pull = -1.0 * f.external;
    // Walk from the kite to the hand. pull(s): the force on the part above s (kite
    // side) from the part below; the line runs along it. pull(s + ds) = pull(s) −
    // (weight + drag)·ds of the element.
    const int n = 3000;
    const double ds = in.lineLengthM / n;
    Vec2d p{0.0, kiteY};  // x relative to the kite
    for (int i = 0; i < n; ++i) {
      const double t = norm(pull);
      const Vec2d tangent = (1.0 / t) * pull;  // from the kite toward the hand
      const double wind = in.windSpeedAt(p.y);
      // Cross-flow part of the wind relative to the (still) line.
      const Vec2d w{wind, 0.0};
      const double along = w.x * tangent.x + w.y * tangent.y;
      const Vec2d across = w - along * tangent;
      const double speedAcross = norm(across);
      const Vec2d drag = (0.5 * in.airDensityKgM3 * def.line.dragCoefficient * def.line.diameterM * speedAcross) * across;
      const Vec2d weight{0.0, -lambda * in.gravityMps2};
      pull = pull - ds * (drag + weight);
      p = p + ds * tangent;
    }
    const double newKiteY = kiteY + (handY - p.y);  // shift so the line ends at the hand's height
    out.alphaDeg = radToDeg(*alpha);
    out.tensionAtKiteN = norm(f.external);
    out.tensionAtHandN = norm(pull);
    out.elevationDeg = radToDeg(std::atan2(newKiteY - handY, -p.x));
    out.kiteAltitudeM = newKiteY;
    out.windAtKiteMps = windKite;
    if (std::abs(newKiteY - kiteY) < 1e-4) return out;
    kiteY = newKiteY;
  }
  return out;
}

}  // namespace tako::sim::test
