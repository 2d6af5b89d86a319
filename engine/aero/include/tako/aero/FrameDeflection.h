#pragma once
/// aero/FrameDeflection: the bamboo spar's bow under the string tension (§3.6, Eq. 6),
/// d(x) = P/(48EI)·(l − 2x)(l² + 2lx − 2x²), I = a·h³/12, x measured from the spar's
/// centre (0 ≤ |x| ≤ l/2). The bent spar keeps its length l, so the sail's projected
/// span shrinks to l′ and its area to S = S_init·l′/l (the area factor fed back into
/// KiteAero). The bow shape is exposed as a grid of offsets for the renderer.

#include "tako/aero/KiteDef.h"

#include "tako/core/Math.h"

#include <span>
#include <vector>

namespace tako::aero {

class FrameDeflection {
 public:
  /// A deflection model for `def`'s bow spar (none when def.frame.bowSpar < 0: the
  /// area factor then stays 1 and the offsets 0). The grid spans the outline.
  FrameDeflection(const KiteDef& def, const KiteMassProperties& mass);

  /// Bends the spar under the line tension (N); a slack line (≤ 0) gives no bow.
  void update(double tensionN);

  /// True when the kite has a bowing spar.
  bool hasBowSpar() const { return m_hasSpar; }
  /// The tension last applied (N, ≥ 0).
  double tensionN() const { return m_tensionN; }
  /// Eq. 6 at the current tension: deflection (m) at distance x (m) from the spar's centre.
  double deflectionM(double xFromCentreM) const;
  /// d(0) = P·l³/(48EI), the bow at the centre relative to the tips (m).
  double centreDeflectionM() const { return deflectionM(0.0); }
  /// EI (N·m²) of the spar section.
  double bendingStiffnessNm2() const { return m_ei; }
  /// The spar's length l (m).
  double spanM() const { return m_spanM; }
  /// The projected span l′ (m) of the bent spar (l′ ≤ l).
  double projectedSpanM() const { return m_projectedSpanM; }
  /// S / S_init = l′ / l (–).
  double areaFactor() const { return m_spanM > 0.0 ? m_projectedSpanM / m_spanM : 1.0; }

  /// Grid points per side (≥ 2; the original's 13).
  int gridPoints() const { return m_n; }
  /// The flat sail's grid point (ix across x, iy along y) (m, body frame).
  Vec3 gridPointFlatBodyM(int ix, int iy) const;
  /// Offsets of the bent sail from the flat grid (m, body frame), row-major
  /// [iy·n + ix]: the spar's centre stays put, the tips move to −z (leeward) and in
  /// toward the centre so that the spar keeps its length.
  std::span<const Vec3> bowOffsetsBodyM() const;

 private:
  bool m_hasSpar = false;
  double m_ei = 0.0;
  double m_spanM = 0.0;
  double m_centreXBodyM = 0.0;
  double m_tensionN = 0.0;
  double m_projectedSpanM = 0.0;
  int m_n = 13;
  Vec2 m_minBodyM = Vec2::Zero();
  Vec2 m_maxBodyM = Vec2::Zero();
  mutable std::vector<Vec3> m_offsets;  // rebuilt lazily by bowOffsetsBodyM()
  mutable bool m_offsetsStale = false;
  std::vector<double> m_chordDeflectionPerN;  // Δg per chord of the arc (m/N), g = d/P
  double m_chordDxSquaredM2 = 0.0;            // Δx² of each chord (m²)
};

}  // namespace tako::aero
