#include "tako/physics/RopeDrag.h"

#include <cassert>
#include <cmath>

namespace tako::physics {

Vec3 linkDragN(const Vec3& linkWorldM, const Vec3& relativeWindWorldMps, const RopeDragParams& params) {
  const double lengthM = linkWorldM.norm();
  if (!(lengthM > 0.0)) return Vec3::Zero();
  // Split the relative wind into along-link and cross-flow parts: a cylinder's
  // drag depends on the cross-flow only (independence principle).
  const Vec3 tangent = linkWorldM / lengthM;
  const Vec3 along = tangent * tangent.dot(relativeWindWorldMps);
  const Vec3 across = relativeWindWorldMps - along;
  // Eq. 2, D = ½·CD·ρ·S·|U|·U, with S = w·L the link's projected (and wetted) area.
  const double halfRhoArea = 0.5 * params.airDensityKgM3 * params.widthM * lengthM;
  // A line has no tangential friction (Cf = 0): its along-flow term is zero and is skipped.
  if (params.tangentialCf == 0.0) return halfRhoArea * (params.crossFlowCd * across.norm() * across);
  return halfRhoArea * (params.crossFlowCd * across.norm() * across + params.tangentialCf * along.norm() * along);
}

void ropeDragForces(std::span<const Vec3> positionsWorldM, std::span<const Vec3> velocitiesWorldMps,
                    std::span<const Vec3> windWorldMps, const RopeDragParams& params, std::span<Vec3> forcesOut) {
  const std::size_t n = positionsWorldM.size();
  assert(velocitiesWorldMps.size() == n && windWorldMps.size() == n && forcesOut.size() == n);
  for (auto& f : forcesOut) f.setZero();
  // Each link feels the wind relative to its own motion (the original used the
  // absolute wind at one point); its force is shared equally by its two nodes.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3 relativeWind =
        0.5 * (windWorldMps[i] + windWorldMps[i + 1]) - 0.5 * (velocitiesWorldMps[i] + velocitiesWorldMps[i + 1]);
    const Vec3 half = 0.5 * linkDragN(positionsWorldM[i + 1] - positionsWorldM[i], relativeWind, params);
    forcesOut[i] += half;
    forcesOut[i + 1] += half;
  }
}

}  // namespace tako::physics
