#include "tako/aero/AeroDebugDraw.h"

#include <cstdio>
#include <string>

namespace tako::aero {

void drawAeroDiagnostics(std::span<const ElementDiagnostics> elements, const KiteAeroState& state,
                         DebugDrawQueue& queue, const AeroDebugDrawScale& scale) {
  // Colours follow the set, so the pitch set and the roll set can be told apart.
  const Color pitch{1.0f, 0.5f, 0.1f, 1.0f}, roll{0.2f, 0.6f, 1.0f, 1.0f}, both{1.0f, 0.9f, 0.2f, 1.0f};
  const Color airflow{0.6f, 1.0f, 0.6f, 0.8f};
  for (const ElementDiagnostics& e : elements) {
    const Color c = e.set == ElementSet::Pitch ? pitch : e.set == ElementSet::Roll ? roll : both;
    queue.arrow(e.workingPointWorldM, scale.metresPerNewton * e.forceWorldN, c, "aero.forces");
    const Vec3 cellWorld = state.cgPositionWorldM + state.orientationWorldFromBody * e.cellCentreBodyM;
    queue.arrow(cellWorld, scale.secondsForAirflow * e.relativeAirflowWorldMps, airflow, "aero.airflow");
    char text[32];
    std::snprintf(text, sizeof text, "%.1f°", radToDeg(e.alphaRad));
    queue.label(e.workingPointWorldM, text, c, "aero.alpha");
  }
}

}  // namespace tako::aero
