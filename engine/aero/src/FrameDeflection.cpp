#include "tako/aero/FrameDeflection.h"

#include <algorithm>
#include <cmath>

namespace tako::aero {

FrameDeflection::FrameDeflection(const KiteDef& def, const KiteMassProperties& mass)
    : m_n(static_cast<int>(def.frame.bowGridPoints)) {
  const Outline o = outlineOf(def);
  m_minBodyM = o.minM - mass.cgM.head<2>();
  m_maxBodyM = o.maxM - mass.cgM.head<2>();
  m_offsets.assign(static_cast<std::size_t>(m_n * m_n), Vec3::Zero());
  if (def.frame.bowSpar >= 0 && static_cast<std::size_t>(def.frame.bowSpar) < def.frame.spars.size()) {
    const SparDef& s = def.frame.spars[static_cast<std::size_t>(def.frame.bowSpar)];
    m_hasSpar = true;
    m_spanM = std::abs(s.toM.x() - s.fromM.x());
    m_centreXBodyM = 0.5 * (s.toM.x() + s.fromM.x()) - mass.cgM.x();
    // I = a·h³/12 for bending about the y axis, the section's depth h along the normal (Eq. 6).
    const double i = def.frame.sectionWidthM * std::pow(def.frame.sectionHeightM, 3) / 12.0;
    m_ei = def.frame.youngsModulusGpa * 1e9 * i;
    // The arc of Eq. 6's curve is measured on 64 chords; d = P·g(x), so each chord's
    // Δg (per newton) is fixed and the arc at any P costs one square root per chord.
    constexpr int kSegments = 64;
    const double l = m_spanM;
    auto gPerN = [&](double x) {
      const double ax = std::min(std::abs(x), 0.5 * l);
      return (l - 2.0 * ax) * (l * l + 2.0 * l * ax - 2.0 * ax * ax) / (48.0 * m_ei);
    };
    const double dx = l / kSegments;
    m_chordDxSquaredM2 = dx * dx;
    for (int k = 1; k <= kSegments; ++k) {
      const double x0 = -0.5 * l + l * (k - 1) / kSegments, x1 = -0.5 * l + l * k / kSegments;
      m_chordDeflectionPerN.push_back(gPerN(x1) - gPerN(x0));
    }
  }
  m_projectedSpanM = m_spanM;
}

double FrameDeflection::deflectionM(double xFromCentreM) const {
  if (!m_hasSpar) return 0.0;
  const double l = m_spanM;
  const double x = std::min(std::abs(xFromCentreM), 0.5 * l);
  // Eq. 6: a simply supported beam loaded at its centre by the tension P.
  return m_tensionN / (48.0 * m_ei) * (l - 2.0 * x) * (l * l + 2.0 * l * x - 2.0 * x * x);
}

void FrameDeflection::update(double tensionN) {
  m_tensionN = std::max(0.0, tensionN);
  if (!m_hasSpar) return;
  // The bent spar keeps its length (§3.6): measure the arc of Eq. 6's curve and shrink
  // the curve uniformly by σ = l / arc, which gives the projected span l′ = σ·l.
  // d(x) = P·g(x), so each chord of the arc is √(Δx² + P²·Δg²) with Δx and Δg fixed
  // (precomputed). Written as l + Σ (chord − Δx), with chord − Δx = P²Δg²/(chord + Δx), so
  // that zero tension gives exactly l and small bows keep their digits.
  const double l = m_spanM;
  const double p2 = m_tensionN * m_tensionN;
  const double dx = std::sqrt(m_chordDxSquaredM2);
  double excess = 0.0;
  for (const double dg : m_chordDeflectionPerN) {
    const double rise2 = p2 * dg * dg;
    excess += rise2 / (std::sqrt(m_chordDxSquaredM2 + rise2) + dx);
  }
  const double arc = l + excess;
  const double sigma = l / arc;
  m_projectedSpanM = sigma * l;

  m_offsetsStale = true;  // the renderer's grid is rebuilt when asked for, not every step
}

std::span<const Vec3> FrameDeflection::bowOffsetsBodyM() const {
  if (m_offsetsStale && m_hasSpar) {
    // The centre stays, the tips go leeward and inward. The bow depends on x only, so
    // one row is computed and copied to the others.
    const double l = m_spanM;
    const double sigma = m_projectedSpanM / l;
    const double d0 = centreDeflectionM();
    for (int ix = 0; ix < m_n; ++ix) {
      const double u = gridPointFlatBodyM(ix, 0).x() - m_centreXBodyM;
      const double uc = std::clamp(u, -0.5 * l, 0.5 * l);
      m_offsets[static_cast<std::size_t>(ix)] = Vec3(uc * (sigma - 1.0), 0.0, sigma * (deflectionM(uc) - d0));
    }
    for (int iy = 1; iy < m_n; ++iy) std::copy_n(m_offsets.begin(), m_n, m_offsets.begin() + iy * m_n);
  }
  m_offsetsStale = false;
  return m_offsets;
}

Vec3 FrameDeflection::gridPointFlatBodyM(int ix, int iy) const {
  const double fx = static_cast<double>(ix) / (m_n - 1), fy = static_cast<double>(iy) / (m_n - 1);
  return Vec3(lerp(m_minBodyM.x(), m_maxBodyM.x(), fx), lerp(m_minBodyM.y(), m_maxBodyM.y(), fy), 0.0);
}

}  // namespace tako::aero
