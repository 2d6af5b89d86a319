#pragma once
/// aero/AeroDebugDraw: turns per-element diagnostics into debug-draw items (core's
/// DebugDrawQueue), for the overlays. Off the hot path.
///
/// Channels: "aero.forces" (each element's lift + drag at its working point),
/// "aero.airflow" (the relative airflow U at each cell centre), "aero.alpha" (a label
/// with α in degrees at each working point).

#include "tako/aero/KiteAero.h"

#include "tako/core/DebugDraw.h"

#include <span>

namespace tako::aero {

/// Scales of the drawn arrows.
struct AeroDebugDrawScale {
  double metresPerNewton = 0.05;    ///< force arrow length per newton (m/N)
  double secondsForAirflow = 0.05;  ///< airflow arrow length per m/s (s), i.e. the distance U covers
};

/// Adds one force arrow, one airflow arrow and one α label per element.
void drawAeroDiagnostics(std::span<const ElementDiagnostics> elements, const KiteAeroState& state,
                         DebugDrawQueue& queue, const AeroDebugDrawScale& scale = {});

}  // namespace tako::aero
