#include "tako/aero/KiteAero.h"

#include "tako/core/Profile.h"

#include <cmath>

namespace tako::aero {
namespace {

// The coefficient curves are cached per kite on a fine α grid so that the hot path
// is a table lookup: 0.25° keeps the seed tables exact (they are linear between whole
// degrees) and the smooth extensions within 1e-4.
constexpr int kCacheSteps = 360;
constexpr double kCacheStepRad = (kPi / 2.0) / kCacheSteps;
constexpr double kInvCacheStepRad = 1.0 / kCacheStepRad;

}  // namespace

Result<KiteAero> KiteAero::create(const KiteDef& def, const CoefficientTables& tables,
                                  std::optional<CoefficientModel> modelOverride) {
  if (def.pitchSet.empty()) return makeError(def.name, "pitch_set", "a kite needs at least one rectangle");
  KiteAero k;
  k.m_model = modelOverride.value_or(def.coefficientModel);
  k.m_aspectRatio = effectiveAspectRatio(def);
  k.m_mass = computeMassProperties(def);
  k.m_bridleBodyM = aero::bridleBodyM(def, k.m_mass);
  k.m_tailsBodyM = aero::tailAttachBodyM(def, k.m_mass);
  k.m_yawDamping = def.yawDamping;
  const Outline outline = outlineOf(def);
  k.m_chordM = outline.heightM();
  k.m_spanM = outline.widthM();

  for (int i = 0; i <= kCacheSteps; ++i) {
    const double a = kCacheStepRad * i;
    const Coefficients c = evaluateCoefficients(tables, k.m_model, k.m_aspectRatio, a);
    k.m_cl.push_back(c.cl);
    k.m_cd.push_back(c.cd);
    k.m_r.push_back(workingPoint(tables, a));
  }

  // Elements: every rectangle cut into its cells. With a separate roll set, each set
  // carries half the force, the pitch set the pitch moment, the roll set the roll
  // moment, and both share the yaw moment (docs/aero.md).
  const bool twoSets = !def.rollSet.empty();
  auto addSet = [&](const std::vector<RectangleDef>& set, ElementSet which) {
    const double fw = twoSets ? 0.5 : 1.0;
    const Vec3 mw = which == ElementSet::Pitch ? Vec3(1.0, 0.0, 0.5)
                    : which == ElementSet::Roll ? Vec3(0.0, 1.0, 0.5)
                                                : Vec3(1.0, 1.0, 1.0);
    for (const auto& r : set) {
      const double cw = r.sizeM.x() / static_cast<double>(r.cellsX);
      const double ch = r.sizeM.y() / static_cast<double>(r.cellsY);
      for (std::int64_t iy = 0; iy < r.cellsY; ++iy) {
        for (std::int64_t ix = 0; ix < r.cellsX; ++ix) {
          const Vec3 file(r.centerM.x() - 0.5 * r.sizeM.x() + (static_cast<double>(ix) + 0.5) * cw,
                          r.centerM.y() - 0.5 * r.sizeM.y() + (static_cast<double>(iy) + 0.5) * ch, 0.0);
          Element e{fileToBody(k.m_mass, file), cw * ch, 0.5 * r.sizeM.y(), 0.5 * r.sizeM.x(), r.sizeM.y(), r.sizeM.x(),
                    fw, mw, which};
          k.m_elements.push_back(e);
          k.m_points.push_back(e.centreBodyM);
        }
      }
    }
  };
  addSet(def.pitchSet, twoSets ? ElementSet::Pitch : ElementSet::Both);
  if (twoSets) addSet(def.rollSet, ElementSet::Roll);
  for (const auto& r : def.pitchSet) k.m_areaM2 += r.sizeM.prod();
  return k;
}

double KiteAero::lookup(const std::vector<double>& curve, double alphaRad) const {
  const double u = alphaRad * kInvCacheStepRad;
  int i = static_cast<int>(u);
  if (i >= kCacheSteps) i = kCacheSteps - 1;
  if (i < 0) i = 0;
  return lerp(curve[static_cast<std::size_t>(i)], curve[static_cast<std::size_t>(i) + 1], u - i);
}

Coefficients KiteAero::coefficientsAt(double alphaRad) const {
  const double a = clamp(alphaRad, 0.0, kPi / 2.0);
  return {lookup(m_cl, a), lookup(m_cd, a)};
}

double KiteAero::workingPointAt(double alphaRad) const { return lookup(m_r, clamp(alphaRad, 0.0, kPi / 2.0)); }

template <class WindAt>
AeroLoads KiteAero::evaluateImpl(const KiteAeroState& s, WindAt windAt, double rho,
                                 std::vector<ElementDiagnostics>* diag) const {
  // Work in the body frame: the plate's normal is +z there, so α and both projections
  // are read straight off the components of U.
  const Mat3 worldFromBody = s.orientationWorldFromBody.toRotationMatrix();
  const Mat3 bodyFromWorld = worldFromBody.transpose();
  const Vec3 vBody = bodyFromWorld * s.velocityWorldMps;
  const Vec3 wBody = bodyFromWorld * s.angularVelocityWorldRadps;
  const double halfRhoArea = 0.5 * rho * s.areaFactor;

  Vec3 forceBody = Vec3::Zero();
  Vec3 momentBody = Vec3::Zero();
  double speedSum = 0.0, weightSum = 0.0;
  if (diag != nullptr) diag->clear();

  for (std::size_t i = 0; i < m_elements.size(); ++i) {
    const Element& e = m_elements[i];
    // The element moves with v + ω × r (the original code left out the rotation; it
    // is what damps pitch and roll).
    const Vec3 u = bodyFromWorld * windAt(i) - (vBody + wBody.cross(e.centreBodyM));
    const double ux = u.x(), uy = u.y(), uz = u.z();
    const double inPlane2 = ux * ux + uy * uy;
    const double speed2 = inPlane2 + uz * uz;
    const double fw = e.forceWeight * e.areaM2;
    ElementDiagnostics d;
    if (speed2 <= 1e-18) {
      if (diag != nullptr) {
        d.set = e.set;
        d.cellCentreBodyM = d.workingPointBodyM = e.centreBodyM;
        d.workingPointWorldM = s.cgPositionWorldM + worldFromBody * e.centreBodyM;
        d.forceWeight = e.forceWeight;
        d.momentWeightBody = e.momentWeightBody;
        diag->push_back(d);
      }
      continue;
    }
    const double speed = std::sqrt(speed2);
    const double inPlane = std::sqrt(inPlane2);
    const double absUz = std::abs(uz);
    const double alpha = std::atan2(absUz, inPlane);
    const double cl = lookup(m_cl, alpha);
    const double cd = lookup(m_cd, alpha);

    // Eq. 2: D = ½ρ·CD·S·|U|·U. Eq. 1 gives lift the direction (U × n) × U; we scale it
    // to |U|² so that CL keeps its textbook meaning (docs/aero.md).
    const double q = halfRhoArea * e.areaM2;
    Vec3 f = (q * cd * speed) * u;
    if (inPlane > 1e-12 * speed) {
      const double sgn = uz < 0.0 ? -1.0 : 1.0;
      const double k = q * cl * sgn * speed / inPlane;
      f += k * (Vec3(0.0, 0.0, speed2) - uz * u);
    }

    // Working point (§3.2, §3.3): r(α) from the leading edge of the parent rectangle,
    // chordwise from the y–z projection, spanwise from the z–x projection; the
    // leading edge is the one the projected flow reaches first.
    const double alphaPitch = std::atan2(absUz, std::abs(uy));
    const double alphaRoll = std::atan2(absUz, std::abs(ux));
    const double rp = lookup(m_r, alphaPitch);
    const double rr = lookup(m_r, alphaRoll);
    const double dy = (uy < 0.0 ? 1.0 : -1.0) * (e.halfChordM - rp * e.chordM);
    const double dx = (ux < 0.0 ? 1.0 : -1.0) * (e.halfSpanM - rr * e.spanM);
    const Vec3 wp(e.centreBodyM.x() + dx, e.centreBodyM.y() + dy, e.centreBodyM.z());

    forceBody += e.forceWeight * f;
    momentBody += e.momentWeightBody.cwiseProduct(wp.cross(f));
    speedSum += fw * speed;
    weightSum += fw;

    if (diag != nullptr) {
      d.set = e.set;
      d.cellCentreBodyM = e.centreBodyM;
      d.workingPointBodyM = wp;
      d.workingPointWorldM = s.cgPositionWorldM + worldFromBody * wp;
      d.relativeAirflowWorldMps = worldFromBody * u;
      d.forceWorldN = worldFromBody * f;
      d.forceWeight = e.forceWeight;
      d.momentWeightBody = e.momentWeightBody;
      d.alphaRad = alpha;
      d.alphaPitchRad = alphaPitch;
      d.alphaRollRad = alphaRoll;
      d.cl = cl;
      d.cd = cd;
      diag->push_back(d);
    }
  }

  // Yaw damping about the normal (§3.3; STACK.md): a flat plate has no aerodynamic yaw
  // moment, so without it the kite swings endlessly. k = C·½ρ|U|·S·c².
  AeroLoads out;
  out.meanAirspeedMps = weightSum > 0.0 ? speedSum / weightSum : 0.0;
  const double kYaw = m_yawDamping * 0.5 * rho * out.meanAirspeedMps * m_areaM2 * s.areaFactor * m_chordM * m_chordM;
  const Vec3 yawBody(0.0, 0.0, -kYaw * wBody.z());
  out.forceWorldN = worldFromBody * forceBody;
  out.momentAboutCgWorldNm = worldFromBody * (momentBody + yawBody);
  out.yawDampingWorldNm = worldFromBody * yawBody;
  return out;
}

AeroLoads KiteAero::evaluate(const KiteAeroState& state, std::span<const Vec3> windWorldAtElements,
                             double airDensityKgM3) const {
  assert(windWorldAtElements.size() == m_elements.size());
  return evaluateImpl(state, [&](std::size_t i) -> const Vec3& { return windWorldAtElements[i]; }, airDensityKgM3, nullptr);
}

AeroLoads KiteAero::evaluate(const KiteAeroState& state, const Vec3& uniformWindWorldMps, double airDensityKgM3) const {
  return evaluateImpl(state, [&](std::size_t) -> const Vec3& { return uniformWindWorldMps; }, airDensityKgM3, nullptr);
}

AeroLoads KiteAero::evaluateWithDiagnostics(const KiteAeroState& state, std::span<const Vec3> windWorldAtElements,
                                            double airDensityKgM3, std::vector<ElementDiagnostics>& out) const {
  assert(windWorldAtElements.size() == m_elements.size());
  return evaluateImpl(state, [&](std::size_t i) -> const Vec3& { return windWorldAtElements[i]; }, airDensityKgM3, &out);
}

}  // namespace tako::aero
