#pragma once
/// fluid/MacVelocity: a velocity field on a staggered (MAC) grid and its trilinear
/// sampling. Each component lives at the centres of the cell faces normal to it:
/// u at x-faces, v at y-faces, w at z-faces. Plain data, copied into snapshots.

#include "tako/core/Math.h"

#include <cstddef>
#include <span>
#include <vector>

namespace tako::fluid {

struct MacVelocity {
  int nx = 0, ny = 0, nz = 0;     ///< cells along X, Y, Z
  Vec3 originM = Vec3::Zero();    ///< the grid's minimum corner (m, world)
  Vec3 cellM = Vec3::Ones();      ///< cell size along X, Y, Z (m)
  std::vector<double> u, v, w;    ///< face velocities (m/s): (nx+1)·ny·nz, nx·(ny+1)·nz, nx·ny·(nz+1)

  /// Allocates zeroed components for nx × ny × nz cells.
  void resize(int cellsX, int cellsY, int cellsZ);
  std::size_t uIndex(int i, int j, int k) const { return static_cast<std::size_t>(i + (nx + 1) * (j + ny * k)); }
  std::size_t vIndex(int i, int j, int k) const { return static_cast<std::size_t>(i + nx * (j + (ny + 1) * k)); }
  std::size_t wIndex(int i, int j, int k) const { return static_cast<std::size_t>(i + nx * (j + ny * k)); }
  /// World position (m) of a face centre: axis 0 = u (x-face i, j, k), 1 = v, 2 = w.
  Vec3 facePosition(int axis, int i, int j, int k) const;
  /// Wind (m/s, world) at a point (m, world): each component trilinear on its own
  /// staggered lattice, so it is continuous everywhere and equals the stored value
  /// exactly at that component's face centres. Outside the grid the point is clamped
  /// onto the nearest sample plane (the edge values continue).
  Vec3 velocityAt(const Vec3& pointWorldM) const;
  /// velocityAt for many points (out.size() == points.size()).
  void sample(std::span<const Vec3> pointsWorldM, std::span<Vec3> outMps) const;
};

}  // namespace tako::fluid
