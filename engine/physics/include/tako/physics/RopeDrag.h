#pragma once
/// physics/RopeDrag: aerodynamic drag on rope links (Eq. 2 of the paper applied per
/// link). A string link is a cylinder that feels only the cross-flow; a tail link is
/// a ribbon with a cross-flow drag and a tangential friction. Plain math, no Bullet.

#include "tako/core/Math.h"

#include <span>

namespace tako::physics {

/// How one rope's links feel the air.
struct RopeDragParams {
  double airDensityKgM3 = 1.21;  ///< air density (kg/m³)
  double widthM = 0.001;         ///< cylinder diameter or ribbon width (m)
  double crossFlowCd = 1.2;      ///< drag coefficient of the flow across the link (–)
  double tangentialCf = 0.0;     ///< friction coefficient of the flow along the link (–); 0 for a line
};

/// Drag on one link (N, world): ½ρ·w·L·(Cd·|v⊥|·v⊥ + Cf·|v∥|·v∥), where L is the link's
/// length, `linkWorldM` = end − start (m, world) and `relativeWindWorldMps` = wind − link
/// velocity (m/s, world), split into the parts across (v⊥) and along (v∥) the link.
Vec3 linkDragN(const Vec3& linkWorldM, const Vec3& relativeWindWorldMps, const RopeDragParams& params);

/// Drag forces (N, world) on every node of a chain: each link's drag (linkDragN, with the
/// wind and velocity averaged over its two end nodes) goes half to each end node.
/// All spans have one entry per node; `forcesOut` is overwritten.
void ropeDragForces(std::span<const Vec3> positionsWorldM, std::span<const Vec3> velocitiesWorldMps,
                    std::span<const Vec3> windWorldMps, const RopeDragParams& params, std::span<Vec3> forcesOut);

}  // namespace tako::physics
