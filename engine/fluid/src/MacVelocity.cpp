#include "tako/fluid/MacVelocity.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tako::fluid {

namespace {

// Why: one trilinear lookup on a lattice of sx × sy × sz samples whose (0,0,0)
// sample sits at grid coordinate 0; coordinates are clamped to the lattice so the
// edge value continues outside it (a constant extrapolation, still continuous).
double trilinear(const std::vector<double>& f, int sx, int sy, int sz, double gx, double gy, double gz) {
  gx = clamp(gx, 0.0, static_cast<double>(sx - 1));
  gy = clamp(gy, 0.0, static_cast<double>(sy - 1));
  gz = clamp(gz, 0.0, static_cast<double>(sz - 1));
  const int i = std::min(static_cast<int>(gx), std::max(sx - 2, 0));
  const int j = std::min(static_cast<int>(gy), std::max(sy - 2, 0));
  const int k = std::min(static_cast<int>(gz), std::max(sz - 2, 0));
  const double fx = gx - i, fy = gy - j, fz = gz - k;
  const int di = sx > 1 ? 1 : 0, dj = sy > 1 ? sx : 0, dk = sz > 1 ? sx * sy : 0;
  const std::size_t c = static_cast<std::size_t>(i + sx * (j + sy * k));
  const double c00 = lerp(f[c], f[c + di], fx), c10 = lerp(f[c + dj], f[c + dj + di], fx);
  const double c01 = lerp(f[c + dk], f[c + dk + di], fx), c11 = lerp(f[c + dk + dj], f[c + dk + dj + di], fx);
  return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

}  // namespace

void MacVelocity::resize(int cellsX, int cellsY, int cellsZ) {
  nx = cellsX;
  ny = cellsY;
  nz = cellsZ;
  u.assign(static_cast<std::size_t>((nx + 1) * ny * nz), 0.0);
  v.assign(static_cast<std::size_t>(nx * (ny + 1) * nz), 0.0);
  w.assign(static_cast<std::size_t>(nx * ny * (nz + 1)), 0.0);
}

Vec3 MacVelocity::facePosition(int axis, int i, int j, int k) const {
  Vec3 g(i + 0.5, j + 0.5, k + 0.5);
  g[axis] -= 0.5;
  return originM + g.cwiseProduct(cellM);
}

Vec3 MacVelocity::velocityAt(const Vec3& p) const {
  // Grid coordinates in cell units; each component's lattice is offset by half a cell on the two other axes.
  const double gx = (p.x() - originM.x()) / cellM.x();
  const double gy = (p.y() - originM.y()) / cellM.y();
  const double gz = (p.z() - originM.z()) / cellM.z();
  return Vec3(trilinear(u, nx + 1, ny, nz, gx, gy - 0.5, gz - 0.5),
              trilinear(v, nx, ny + 1, nz, gx - 0.5, gy, gz - 0.5),
              trilinear(w, nx, ny, nz + 1, gx - 0.5, gy - 0.5, gz));
}

void MacVelocity::sample(std::span<const Vec3> points, std::span<Vec3> out) const {
  assert(points.size() == out.size());
  for (std::size_t n = 0; n < points.size(); ++n) out[n] = velocityAt(points[n]);
}

}  // namespace tako::fluid
