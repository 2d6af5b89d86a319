#include "tako/debug/Overlays.h"

#include "tako/aero/AeroDebugDraw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tako::debug {
namespace {

std::size_t indexOf(std::string_view name) {
  for (std::size_t i = 0; i < kOverlayNames.size(); ++i)
    if (kOverlayNames[i] == name) return i;
  return kOverlayNames.size();
}

Vec3 toWorld(const sim::KiteView& k, const Vec3& bodyM) { return k.positionWorldM + k.orientationWorld * bodyM; }

// A colour ramp for wind speed: blue (calm) through green to red (twice the reference).
Color speedColour(double speed, double reference) {
  const double t = std::clamp(speed / std::max(reference * 2.0, 1e-6), 0.0, 1.0);
  return Color{static_cast<float>(std::min(1.0, 2.0 * t)), static_cast<float>(1.0 - std::abs(2.0 * t - 1.0)),
               static_cast<float>(std::max(0.0, 1.0 - 2.0 * t)), 1.0f};
}

void drawRectangles(const sim::KiteView& k, const aero::KiteDef& def, const std::vector<aero::RectangleDef>& set,
                    const Color& colour, std::size_t& elementIndex, DebugDrawQueue& queue, std::size_t& added) {
  const aero::KiteMassProperties mass = aero::computeMassProperties(def);
  // Lifted a centimetre off the sail toward the wind so the lines are not hidden in it.
  const double lift = 0.01;
  for (const aero::RectangleDef& r : set) {
    const auto cx = std::max<std::int64_t>(1, r.cellsX), cy = std::max<std::int64_t>(1, r.cellsY);
    for (std::int64_t iy = 0; iy < cy; ++iy)
      for (std::int64_t ix = 0; ix < cx; ++ix) {
        const Vec2 size(r.sizeM.x() / static_cast<double>(cx), r.sizeM.y() / static_cast<double>(cy));
        const Vec2 lo = r.centerM - 0.5 * r.sizeM + Vec2(size.x() * static_cast<double>(ix), size.y() * static_cast<double>(iy));
        const std::array<Vec2, 4> c = {lo, lo + Vec2(size.x(), 0.0), lo + size, lo + Vec2(0.0, size.y())};
        for (int e = 0; e < 4; ++e) {
          const Vec3 a = aero::fileToBody(mass, Vec3(c[static_cast<std::size_t>(e)].x(), c[static_cast<std::size_t>(e)].y(), lift));
          const Vec3 b = aero::fileToBody(mass, Vec3(c[static_cast<std::size_t>((e + 1) % 4)].x(), c[static_cast<std::size_t>((e + 1) % 4)].y(), lift));
          queue.line(toWorld(k, a), toWorld(k, b), colour, "debug.elements");
          ++added;
        }
        if (elementIndex < k.elements.size()) {
          const aero::ElementDiagnostics& d = k.elements[elementIndex];
          char text[64];
          std::snprintf(text, sizeof text, "a %.0f CL %.2f CD %.2f", radToDeg(d.alphaRad), d.cl, d.cd);
          queue.label(d.workingPointWorldM, text, colour, "debug.elements");
          ++added;
        }
        ++elementIndex;
      }
  }
}

}  // namespace

Vec3 tailPullAtKiteN(const sim::RopeView& tail, double tailMassKg, double gravityMps2) {
  if (tail.nodesWorldM.size() < 2 || !(tailMassKg > 0.0)) return Vec3::Zero();
  const Vec3 link = tail.nodesWorldM[1] - tail.nodesWorldM[0];
  if (!allFinite(link) || link.norm() < 1e-9) return Vec3::Zero();
  const Vec3 down = link.normalized();
  // Tension along the link whose vertical component is the weight W: T = W / (−d_y) · d.
  const double weightN = tailMassKg * gravityMps2;
  return weightN / std::max(-down.y(), 0.1) * down;
}

Status OverlaySet::set(std::string_view name, bool on) {
  if (name == "all") {
    m_on.fill(on);
    return Status::success();
  }
  const std::size_t i = indexOf(name);
  if (i == kOverlayNames.size()) {
    std::string known;
    for (auto n : kOverlayNames) known += (known.empty() ? "" : ", ") + std::string(n);
    return makeError("", "overlay", "unknown overlay '" + std::string(name) + "' (known: " + known + ", all)");
  }
  m_on[i] = on;
  return Status::success();
}

bool OverlaySet::enabled(std::string_view name) const {
  const std::size_t i = indexOf(name);
  return i < m_on.size() && m_on[i];
}

bool OverlaySet::anyEnabled() const { return std::any_of(m_on.begin(), m_on.end(), [](bool b) { return b; }); }
bool OverlaySet::needsElements() const { return enabled("forces") || enabled("elements") || enabled("curves"); }
bool OverlaySet::needsWind() const { return enabled("wind") || enabled("terrain-cells"); }

std::size_t buildOverlays(const OverlaySet& overlays, const sim::WorldSnapshot& snapshot, const OverlayContext& context,
                          DebugDrawQueue& queue) {
  std::size_t added = 0;
  if (overlays.enabled("forces")) {
    for (const sim::KiteView& k : snapshot.kites) {
      // Per element: lift + drag at its working point (aero's own drawing).
      if (!k.elements.empty()) {
        aero::KiteAeroState state;
        state.cgPositionWorldM = k.positionWorldM;
        state.orientationWorldFromBody = k.orientationWorld;
        state.areaFactor = k.areaFactor;
        state.velocityWorldMps = k.velocityWorldMps;
        state.angularVelocityWorldRadps = k.angularVelocityWorldRadps;
        aero::AeroDebugDrawScale scale;
        scale.metresPerNewton = context.metresPerNewton;
        aero::drawAeroDiagnostics(k.elements, state, queue, scale);
        added += 3 * k.elements.size();
      }
      // The kite's totals: aero (white) and gravity (violet) at the CG, the string's pull (amber) at the bridle.
      const double s = context.metresPerNewton;
      queue.arrow(k.positionWorldM, s * k.aeroForceWorldN, Color{1, 1, 1, 1}, "debug.forces");
      queue.arrow(k.positionWorldM, s * k.gravityForceWorldN, Color{0.7f, 0.3f, 1, 1}, "debug.forces");
      queue.arrow(toWorld(k, k.bridleBodyM), s * k.stringForceAtKiteWorldN, Color{1, 0.65f, 0, 1}, "debug.forces");
      added += 3;
    }
    // Each tail's pull (green) at its attachment, on its own, larger scale.
    for (std::size_t i = 0; i < snapshot.kites.size() && i < context.kites.size(); ++i) {
      const sim::KiteView& k = snapshot.kites[i];
      for (std::size_t t = 0; t < k.tails.size() && t < context.kites[i].tails.size(); ++t) {
        const Vec3 pull = tailPullAtKiteN(k.tails[t], context.kites[i].tails[t].massKg, context.gravityMps2);
        if (pull.isZero()) continue;
        const Vec3 at = k.tails[t].nodesWorldM.front();
        queue.arrow(at, context.tailMetresPerNewton * pull, Color{0.3f, 1.0f, 0.4f, 1}, "debug.forces");
        char text[32];
        std::snprintf(text, sizeof text, "tail %.3f N", pull.norm());
        queue.label(at + context.tailMetresPerNewton * pull, text, Color{0.3f, 1.0f, 0.4f, 1}, "debug.forces");
        added += 2;
      }
    }
  }
  if (overlays.enabled("elements")) {
    for (std::size_t i = 0; i < snapshot.kites.size() && i < context.kites.size(); ++i) {
      const sim::KiteView& k = snapshot.kites[i];
      const aero::KiteDef& def = context.kites[i];
      std::size_t element = 0;
      drawRectangles(k, def, def.pitchSet, Color{1, 0.9f, 0.1f, 1}, element, queue, added);
      drawRectangles(k, def, def.rollSet, Color{0.2f, 0.9f, 1, 1}, element, queue, added);
    }
  }
  const fluid::WindSnapshot* wind = snapshot.wind.get();
  if (overlays.enabled("wind") && wind != nullptr && wind->velocity.nx > 0) {
    const fluid::MacVelocity& v = wind->velocity;
    const Vec3 size(v.cellM.x() * v.nx, v.cellM.y() * v.ny, v.cellM.z() * v.nz);
    const double y = v.originM.y() + std::clamp(context.windSliceHeightM, 0.0, size.y());
    const int n = std::max(2, context.windArrowsPerSide);
    // The reference for colours: the wind at the slice's centre.
    const double reference = v.velocityAt(Vec3(v.originM.x() + 0.5 * size.x(), y, v.originM.z() + 0.5 * size.z())).norm();
    for (int iz = 0; iz < n; ++iz)
      for (int ix = 0; ix < n; ++ix) {
        const Vec3 p(v.originM.x() + (ix + 0.5) * size.x() / n, y, v.originM.z() + (iz + 0.5) * size.z() / n);
        const Vec3 u = wind->velocityAt(p);
        queue.arrow(p, context.windArrowSeconds * u, speedColour(u.norm(), reference), "debug.wind");
        ++added;
      }
  }
  if (overlays.enabled("terrain-cells") && wind != nullptr && wind->velocity.nx > 0) {
    const fluid::MacVelocity& v = wind->velocity;
    const Color colour{0.55f, 0.35f, 0.15f, 1.0f};
    for (int k = 0; k < v.nz; ++k)
      for (int j = 0; j < v.ny; ++j)
        for (int i = 0; i < v.nx; ++i) {
          const std::size_t index = static_cast<std::size_t>(i + v.nx * (j + v.ny * k));
          if (index >= wind->solidCells.size() || wind->solidCells[index] == 0) continue;
          // Only the cells with open air above them: the surface the wind sees.
          const std::size_t above = static_cast<std::size_t>(i + v.nx * (j + 1 + v.ny * k));
          if (j + 1 < v.ny && wind->solidCells[above] != 0) continue;
          const Vec3 lo = v.originM + Vec3(i * v.cellM.x(), j * v.cellM.y(), k * v.cellM.z());
          const Vec3 d = v.cellM;
          const std::array<Vec3, 8> c = {lo, lo + Vec3(d.x(), 0, 0), lo + Vec3(d.x(), 0, d.z()), lo + Vec3(0, 0, d.z()),
                                         lo + Vec3(0, d.y(), 0), lo + Vec3(d.x(), d.y(), 0), lo + d, lo + Vec3(0, d.y(), d.z())};
          const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
          for (const auto& e : edges) queue.line(c[static_cast<std::size_t>(e[0])], c[static_cast<std::size_t>(e[1])], colour, "debug.terrain-cells");
          added += 12;
        }
  }
  return added;
}

}  // namespace tako::debug
