#pragma once
/// fluid/MacVelocity: a velocity field on a staggered (MAC) grid and its trilinear
/// sampling. Each component lives at the centres of the cell faces normal to it:
/// u at x-faces, v at y-faces, w at z-faces. Plain data, copied into snapshots.
/// Single precision: a face value is rounded to 6e-8 of itself, far below what a wind
/// step changes and what the projection leaves (docs/wind.md, "Mixed precision");
/// sampling interpolates in double.

#include "tako/core/Math.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace tako::fluid {

struct MacVelocity {
  int nx = 0, ny = 0, nz = 0;     ///< cells along X, Y, Z
  Vec3 originM = Vec3::Zero();    ///< the grid's minimum corner (m, world)
  Vec3 cellM = Vec3::Ones();      ///< cell size along X, Y, Z (m)
  /// Face velocities (m/s), each component on one shared ghost-padded lattice of
  /// (nx + 3)·(ny + 3)·(nz + 3) slots: face (i, j, k) of any component is slot
  /// (i + 1) + sy·(j + 1) + sz·(k + 1) (uIndex, vIndex, wIndex). u has nx + 1 faces along
  /// x, v has ny + 1 along y, w has nz + 1 along z; the slots around them (the ghosts)
  /// hold the nearest face's value after each wind step (advection reads them as the
  /// clamped edge), so read faces through the index functions.
  std::vector<float> u, v, w;
  std::ptrdiff_t sy = 0, sz = 0;  ///< the lattice's strides along y and z (slots)

  /// Allocates zeroed components for nx × ny × nz cells.
  void resize(int cellsX, int cellsY, int cellsZ);
  std::size_t slot(int i, int j, int k) const { return static_cast<std::size_t>((i + 1) + sy * (j + 1) + sz * (k + 1)); }
  std::size_t uIndex(int i, int j, int k) const { return slot(i, j, k); }
  std::size_t vIndex(int i, int j, int k) const { return slot(i, j, k); }
  std::size_t wIndex(int i, int j, int k) const { return slot(i, j, k); }
  /// Sets every slot that is not a face to the nearest face's value (per component).
  void fillGhosts();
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
