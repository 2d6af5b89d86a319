#include "tako/aero/KiteAero.h"

#include <algorithm>
#include <cmath>

namespace tako::aero {
namespace {

// The coefficient curves are cached per kite so that the hot path is a table lookup
// without trigonometry. The index is the pseudo-angle w = a / (a + b) for α = atan(a/b)
// (w = tan α / (1 + tan α)): monotonic, 0 at 0°, ½ at 45°, 1 at 90°, and nearly
// uniform in α (dα/dw between 1 and 2), so 1024 steps resolve α to 0.11° or better.
constexpr int kCacheSteps = 1024;

// The pseudo-angle of a ≥ 0 over b ≥ 0; 0 when both vanish (flow along the other
// axis only: then that projection carries no force anyway).
inline double pseudoAngle(double a, double b) { return a + b > 0.0 ? a / (a + b) : 0.0; }

}  // namespace

// Both evaluation paths end here: yaw damping about the normal (§3.3; STACK.md), since a
// flat plate has no aerodynamic yaw moment and without it the kite swings endlessly,
// k = C·½ρ|U|·S·c²; then the body-frame sums turned into the world frame.
AeroLoads KiteAero::assembleLoads(const Mat3& worldFromBody, const Vec3& forceBody, const Vec3& momentBody,
                                  double meanAirspeedMps, double yawRateBodyRadps, double rho, double areaFactor) const {
  AeroLoads out;
  out.meanAirspeedMps = meanAirspeedMps;
  const double kYaw = m_yawDamping * 0.5 * rho * meanAirspeedMps * m_areaM2 * areaFactor * m_chordM * m_chordM;
  const Vec3 yawBody(0.0, 0.0, -kYaw * yawRateBodyRadps);
  out.forceWorldN = worldFromBody * forceBody;
  out.momentAboutCgWorldNm = worldFromBody * (momentBody + yawBody);
  out.yawDampingWorldNm = worldFromBody * yawBody;
  return out;
}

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
    const double w = static_cast<double>(i) / kCacheSteps;
    const double a = std::atan2(w, 1.0 - w);
    const Coefficients c = evaluateCoefficients(tables, k.m_model, k.m_aspectRatio, a);
    k.m_clcd.push_back(c.cl);
    k.m_clcd.push_back(c.cd);
    k.m_r.push_back(workingPoint(tables, a));
  }

  // Elements: every rectangle cut into its cells. With a separate roll set, each set
  // carries half the force, the pitch set the pitch moment, the roll set the roll
  // moment, and both share the yaw moment (docs/aero.md).
  const bool twoSets = !def.rollSet.empty();
  auto addSet = [&](const std::vector<RectangleDef>& set, ElementSet which) {
    const double fw = twoSets ? 0.5 : 1.0;
    const Vec3 mw = which == ElementSet::Pitch  ? Vec3(1.0, 0.0, 0.5)
                    : which == ElementSet::Roll ? Vec3(0.0, 1.0, 0.5)
                                                : Vec3(1.0, 1.0, 1.0);
    for (const auto& r : set) {
      const double cw = r.sizeM.x() / static_cast<double>(r.cellsX);
      const double ch = r.sizeM.y() / static_cast<double>(r.cellsY);
      for (std::int64_t iy = 0; iy < r.cellsY; ++iy) {
        for (std::int64_t ix = 0; ix < r.cellsX; ++ix) {
          const Vec3 file(r.centerM.x() - 0.5 * r.sizeM.x() + (static_cast<double>(ix) + 0.5) * cw,
                          r.centerM.y() - 0.5 * r.sizeM.y() + (static_cast<double>(iy) + 0.5) * ch, 0.0);
          Element e{fileToBody(k.m_mass, file),
                    cw * ch,
                    0.5 * r.sizeM.y(),
                    0.5 * r.sizeM.x(),
                    r.sizeM.y(),
                    r.sizeM.x(),
                    fw,
                    mw,
                    which};
          k.m_elements.push_back(e);
          k.m_points.push_back(e.centreBodyM);
        }
      }
    }
  };
  addSet(def.pitchSet, twoSets ? ElementSet::Pitch : ElementSet::Both);
  if (twoSets) addSet(def.rollSet, ElementSet::Roll);

  // The same elements as batches for the hot path; padding lanes have zero area and
  // weight, so they add nothing.
  const std::size_t n = k.m_elements.size();
  for (std::size_t b = 0; b * kBatch < n; ++b) {
    Batch batch;
    for (Lane* lane : {&batch.cx, &batch.cy, &batch.area, &batch.halfChord, &batch.chord, &batch.halfSpan, &batch.span,
                       &batch.forceWeight, &batch.mwx, &batch.mwy, &batch.mwz}) {
      lane->setZero();
    }
    for (int j = 0; j < kBatch && b * kBatch + static_cast<std::size_t>(j) < n; ++j) {
      const Element& e = k.m_elements[b * kBatch + static_cast<std::size_t>(j)];
      // The sail is the body's z = 0 plane: every piece of mass lies in it.
      assert(e.centreBodyM.z() == 0.0);
      batch.cx[j] = e.centreBodyM.x();
      batch.cy[j] = e.centreBodyM.y();
      batch.area[j] = e.areaM2;
      batch.halfChord[j] = e.halfChordM;
      batch.chord[j] = e.chordM;
      batch.halfSpan[j] = e.halfSpanM;
      batch.span[j] = e.spanM;
      batch.forceWeight[j] = e.forceWeight;
      batch.mwx[j] = e.momentWeightBody.x();
      batch.mwy[j] = e.momentWeightBody.y();
      batch.mwz[j] = e.momentWeightBody.z();
      k.m_weightedAreaM2 += e.forceWeight * e.areaM2;
    }
    k.m_batches.push_back(batch);
  }
  for (const auto& r : def.pitchSet) k.m_areaM2 += r.sizeM.prod();
  return k;
}

double KiteAero::lookup(const std::vector<double>& curve, double w) const {
  // w ∈ [0, 1] by construction; a NaN from a non-finite state reads sample 0 (the
  // NaN still reaches the output, where the simulation checks it) instead of
  // indexing outside the table.
  const double u = w >= 0.0 ? w * kCacheSteps : 0.0;
  const int i = std::min(static_cast<int>(u), kCacheSteps - 1);
  const double* c = curve.data() + i;
  return lerp(c[0], c[1], u - i);
}

Coefficients KiteAero::lookupLiftDrag(double w) const {
  const double u = w >= 0.0 ? w * kCacheSteps : 0.0;  // NaN-safe, as lookup()
  const int i = std::min(static_cast<int>(u), kCacheSteps - 1);
  const double t = u - i;
  const double* c = m_clcd.data() + 2 * i;
  return {lerp(c[0], c[2], t), lerp(c[1], c[3], t)};
}

Coefficients KiteAero::coefficientsAt(double alphaRad) const {
  const double a = clamp(alphaRad, 0.0, kPi / 2.0);
  return lookupLiftDrag(pseudoAngle(std::sin(a), std::cos(a)));
}

double KiteAero::workingPointAt(double alphaRad) const {
  const double a = clamp(alphaRad, 0.0, kPi / 2.0);
  return lookup(m_r, pseudoAngle(std::sin(a), std::cos(a)));
}

template <class WindAt>
AeroLoads KiteAero::evaluateImpl(const KiteAeroState& s, WindAt windBodyAt, double rho,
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
    const Vec3 u = windBodyAt(bodyFromWorld, i) - (vBody + wBody.cross(e.centreBodyM));
    const double ux = u.x(), uy = u.y(), uz = u.z();
    const double inPlane2 = ux * ux + uy * uy;
    const double speed2 = inPlane2 + uz * uz;
    Vec3 f = Vec3::Zero();
    Vec3 wp = e.centreBodyM;
    double speed = 0.0, cl = 0.0, cd = 0.0;
    // Still air over this element: no force (and no angle to speak of). Written so
    // that a NaN airflow takes the force path and shows up in the output.
    if (!(speed2 <= 1e-18)) {
      speed = std::sqrt(speed2);
      const double inPlane = std::sqrt(inPlane2);
      const double absUx = std::abs(ux), absUy = std::abs(uy), absUz = std::abs(uz);
      // Four quotients share one division (the hot path's costliest operation): the
      // pseudo-angles of the full flow and of both projections, and 1/|U_in-plane|.
      const double pA = absUz + inPlane, pP = absUz + absUy, pR = absUz + absUx;
      double invA, invP, invR, invIn;
      if (pP > 0.0 && pR > 0.0 && inPlane > 1e-12 * speed) {
        const double pAP = pA * pP, pRI = pR * inPlane;
        const double inv = 1.0 / (pAP * pRI);
        invA = pP * pRI * inv;
        invP = pA * pRI * inv;
        invR = pAP * inPlane * inv;
        invIn = pAP * pR * inv;
      } else {
        // Flow along one body axis: the degenerate projections take pseudo-angle 0.
        invA = 1.0 / pA;
        invP = pP > 0.0 ? 1.0 / pP : 0.0;
        invR = pR > 0.0 ? 1.0 / pR : 0.0;
        invIn = 0.0;
      }
      const double wAlpha = absUz * invA;
      const Coefficients c = lookupLiftDrag(wAlpha);
      cl = c.cl;
      cd = c.cd;

      // Eq. 2: D = ½ρ·CD·S·|U|·U. Eq. 1 gives lift the direction (U × n) × U; we scale
      // it to |U|² so that CL keeps its textbook meaning (docs/aero.md). Face-on
      // (no in-plane flow) there is no lift direction, and CL(90°) = 0 anyway.
      const double q = halfRhoArea * e.areaM2;
      f = (q * cd * speed) * u;
      const double k = (uz < 0.0 ? -q : q) * cl * speed * invIn;
      f += k * Vec3(-uz * ux, -uz * uy, speed2 - uz * uz);

      // Working point (§3.2, §3.3): r(α) from the leading edge of the parent rectangle,
      // chordwise from the y–z projection, spanwise from the z–x projection; the
      // leading edge is the one the projected flow reaches first.
      const double rp = lookup(m_r, absUz * invP);
      const double rr = lookup(m_r, absUz * invR);
      wp.y() += (uy < 0.0 ? 1.0 : -1.0) * (e.halfChordM - rp * e.chordM);
      wp.x() += (ux < 0.0 ? 1.0 : -1.0) * (e.halfSpanM - rr * e.spanM);
    }

    forceBody += e.forceWeight * f;
    momentBody += e.momentWeightBody.cwiseProduct(wp.cross(f));
    const double fw = e.forceWeight * e.areaM2;
    speedSum += fw * speed;
    weightSum += fw;

    if (diag != nullptr) {
      ElementDiagnostics d;
      const double absUz = std::abs(uz), inPlane = std::sqrt(inPlane2);
      d.set = e.set;
      d.cellCentreBodyM = e.centreBodyM;
      d.workingPointBodyM = wp;
      d.workingPointWorldM = s.cgPositionWorldM + worldFromBody * wp;
      d.relativeAirflowWorldMps = worldFromBody * u;
      d.forceWorldN = worldFromBody * f;
      d.forceWeight = e.forceWeight;
      d.momentWeightBody = e.momentWeightBody;
      const bool still = speed2 <= 1e-18;
      d.alphaRad = still ? 0.0 : std::atan2(absUz, inPlane);
      d.alphaPitchRad = still ? 0.0 : std::atan2(absUz, std::abs(uy));
      d.alphaRollRad = still ? 0.0 : std::atan2(absUz, std::abs(ux));
      d.cl = cl;
      d.cd = cd;
      diag->push_back(d);
    }
  }

  const double meanAirspeedMps = weightSum > 0.0 ? speedSum / weightSum : 0.0;
  return assembleLoads(worldFromBody, forceBody, momentBody, meanAirspeedMps, wBody.z(), rho, s.areaFactor);
}

AeroLoads KiteAero::evaluateBatches(const KiteAeroState& s, const Vec3* windWorld, const Vec3* uniformWindBody,
                                    double rho) const {
  // The same rules as evaluateImpl (read the comments there), element-parallel.
  const Mat3 worldFromBody = s.orientationWorldFromBody.toRotationMatrix();
  const Mat3 bodyFromWorld = worldFromBody.transpose();
  const Vec3 v = bodyFromWorld * s.velocityWorldMps;
  const Vec3 w = bodyFromWorld * s.angularVelocityWorldRadps;
  const double halfRhoArea = 0.5 * rho * s.areaFactor;
  const std::size_t n = m_elements.size();

  Vec3 forceBody = Vec3::Zero();
  Vec3 momentBody = Vec3::Zero();
  double speedSum = 0.0;
  // Eigen 3.4 does not vectorise select() or sign(), so the degenerate cases are
  // handled with max() guards instead of branches: a guarded quotient is 0 exactly
  // where its numerator is 0 (see the comments on each line).
  constexpr double kTiny = 1e-300;
  Lane wx, wy, wz, cl, cd, rp, rr;
  for (std::size_t b = 0; b < m_batches.size(); ++b) {
    const Batch& e = m_batches[b];
    // Wind in the body frame per lane (padding lanes: still air, and zero area).
    if (uniformWindBody != nullptr) {
      wx.setConstant(uniformWindBody->x());
      wy.setConstant(uniformWindBody->y());
      wz.setConstant(uniformWindBody->z());
    } else {
      Lane gx, gy, gz;
      for (int j = 0; j < kBatch; ++j) {
        const std::size_t i = b * kBatch + static_cast<std::size_t>(j);
        const Vec3 g = i < n ? windWorld[i] : Vec3::Zero();
        gx[j] = g.x();
        gy[j] = g.y();
        gz[j] = g.z();
      }
      wx = bodyFromWorld(0, 0) * gx + bodyFromWorld(0, 1) * gy + bodyFromWorld(0, 2) * gz;
      wy = bodyFromWorld(1, 0) * gx + bodyFromWorld(1, 1) * gy + bodyFromWorld(1, 2) * gz;
      wz = bodyFromWorld(2, 0) * gx + bodyFromWorld(2, 1) * gy + bodyFromWorld(2, 2) * gz;
    }
    // U = wind − (v + ω × r), r = (cx, cy, 0).
    const Lane ux = wx - v.x() + w.z() * e.cy;
    const Lane uy = wy - v.y() - w.z() * e.cx;
    const Lane uz = wz - v.z() - (w.x() * e.cy - w.y() * e.cx);
    const Lane inPlane2 = ux * ux + uy * uy;
    const Lane speed2 = inPlane2 + uz * uz;
    const Lane speed = speed2.sqrt();
    const Lane inPlane = inPlane2.sqrt();
    const Lane aux = ux.abs(), auy = uy.abs(), auz = uz.abs();
    // Pseudo-angles: a sum is 0 only when |U_z| (the numerator) is 0 too.
    const Lane wA = auz / (auz + inPlane).max(kTiny);
    const Lane wP = auz / (auz + auy).max(kTiny);
    const Lane wR = auz / (auz + aux).max(kTiny);
    // Signs as x/|x|: 0 at x = 0, where what they multiply vanishes (CL(0) = 0; r = ½
    // puts the working point at the centre).
    const Lane sgnX = ux / aux.max(kTiny), sgnY = uy / auy.max(kTiny), sgnZ = uz / auz.max(kTiny);
    // |U_x|, |U_y| ≤ |U_in-plane|, so these ratios stay bounded as it vanishes.
    const Lane invIn = inPlane.max(kTiny).inverse();
    for (int j = 0; j < kBatch; ++j) {
      const Coefficients c = lookupLiftDrag(wA[j]);
      cl[j] = c.cl;
      cd[j] = c.cd;
      rp[j] = lookup(m_r, wP[j]);
      rr[j] = lookup(m_r, wR[j]);
    }
    const Lane q = halfRhoArea * e.area;
    const Lane dragK = q * cd * speed;
    const Lane liftK = sgnZ * q * cl * speed;  // lift = liftK·(−U_z U_x/|U_in|, −U_z U_y/|U_in|, |U_in|)
    const Lane fx = dragK * ux - liftK * uz * ux * invIn;
    const Lane fy = dragK * uy - liftK * uz * uy * invIn;
    const Lane fz = dragK * uz + liftK * inPlane;
    const Lane wpx = e.cx - sgnX * (e.halfSpan - rr * e.span);
    const Lane wpy = e.cy - sgnY * (e.halfChord - rp * e.chord);
    forceBody += Vec3((e.forceWeight * fx).sum(), (e.forceWeight * fy).sum(), (e.forceWeight * fz).sum());
    momentBody += Vec3((e.mwx * wpy * fz).sum(), -(e.mwy * wpx * fz).sum(), (e.mwz * (wpx * fy - wpy * fx)).sum());
    speedSum += (e.forceWeight * e.area * speed).sum();
  }

  const double meanAirspeedMps = m_weightedAreaM2 > 0.0 ? speedSum / m_weightedAreaM2 : 0.0;
  return assembleLoads(worldFromBody, forceBody, momentBody, meanAirspeedMps, w.z(), rho, s.areaFactor);
}

AeroLoads KiteAero::evaluate(const KiteAeroState& state, std::span<const Vec3> windWorldAtElements,
                             double airDensityKgM3) const {
  assert(windWorldAtElements.size() == m_elements.size());
  return evaluateBatches(state, windWorldAtElements.data(), nullptr, airDensityKgM3);
}

AeroLoads KiteAero::evaluate(const KiteAeroState& state, const Vec3& uniformWindWorldMps, double airDensityKgM3) const {
  // One wind for every element: turn it into the body frame once.
  const Vec3 windBody = state.orientationWorldFromBody.conjugate() * uniformWindWorldMps;
  return evaluateBatches(state, nullptr, &windBody, airDensityKgM3);
}

AeroLoads KiteAero::evaluateWithDiagnostics(const KiteAeroState& state, std::span<const Vec3> windWorldAtElements,
                                            double airDensityKgM3, std::vector<ElementDiagnostics>& out) const {
  assert(windWorldAtElements.size() == m_elements.size());
  return evaluateImpl(
      state, [&](const Mat3& bodyFromWorld, std::size_t i) -> Vec3 { return bodyFromWorld * windWorldAtElements[i]; },
      airDensityKgM3, &out);
}

}  // namespace tako::aero
