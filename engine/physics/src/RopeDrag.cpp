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
  // absolute wind at one point); its force is shared equally by its two nodes. This is
  // linkDragN written out in scalars for the hot path (one division, two square roots
  // per link, no temporaries); tests check the two against each other.
  const double halfRhoWidth = 0.5 * params.airDensityKgM3 * params.widthM;
  const double cd = params.crossFlowCd, cf = params.tangentialCf;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3& p0 = positionsWorldM[i];
    const Vec3& p1 = positionsWorldM[i + 1];
    const double lx = p1.x() - p0.x(), ly = p1.y() - p0.y(), lz = p1.z() - p0.z();
    const double length2 = lx * lx + ly * ly + lz * lz;
    if (!(length2 > 0.0)) continue;
    const Vec3& w0 = windWorldMps[i];
    const Vec3& w1 = windWorldMps[i + 1];
    const Vec3& v0 = velocitiesWorldMps[i];
    const Vec3& v1 = velocitiesWorldMps[i + 1];
    const double ux = 0.5 * (w0.x() + w1.x()) - 0.5 * (v0.x() + v1.x());
    const double uy = 0.5 * (w0.y() + w1.y()) - 0.5 * (v0.y() + v1.y());
    const double uz = 0.5 * (w0.z() + w1.z()) - 0.5 * (v0.z() + v1.z());
    const double length = std::sqrt(length2);
    // Along-link speed t·U and the cross-flow remainder U − (t·U)t.
    const double alongScale = (lx * ux + ly * uy + lz * uz) / length2;  // (t·U)/L
    const double ax = alongScale * lx, ay = alongScale * ly, az = alongScale * lz;
    const double cx = ux - ax, cy = uy - ay, cz = uz - az;
    const double across = std::sqrt(cx * cx + cy * cy + cz * cz);
    const double k = 0.5 * halfRhoWidth * length;  // half the link's force to each node
    double fx = cd * across * cx, fy = cd * across * cy, fz = cd * across * cz;
    if (cf != 0.0) {
      const double along = std::sqrt(ax * ax + ay * ay + az * az);
      fx += cf * along * ax;
      fy += cf * along * ay;
      fz += cf * along * az;
    }
    const Vec3 half(k * fx, k * fy, k * fz);
    forcesOut[i] += half;
    forcesOut[i + 1] += half;
  }
}

}  // namespace tako::physics
