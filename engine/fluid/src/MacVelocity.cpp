#include "tako/fluid/MacVelocity.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace tako::fluid {

namespace {

// Why: one trilinear lookup on a component of sx × sy × sz faces whose face (0,0,0)
// is at f and sits at grid coordinate 0 (rows dj, planes dk apart); coordinates are
// clamped to the faces so the edge value continues outside them (a constant
// extrapolation, still continuous).
double trilinear(const float* f, std::ptrdiff_t dj, std::ptrdiff_t dk, int sx, int sy, int sz, double gx, double gy,
                 double gz) {
  gx = clamp(gx, 0.0, static_cast<double>(sx - 1));
  gy = clamp(gy, 0.0, static_cast<double>(sy - 1));
  gz = clamp(gz, 0.0, static_cast<double>(sz - 1));
  const int i = std::min(static_cast<int>(gx), std::max(sx - 2, 0));
  const int j = std::min(static_cast<int>(gy), std::max(sy - 2, 0));
  const int k = std::min(static_cast<int>(gz), std::max(sz - 2, 0));
  const double fx = gx - i, fy = gy - j, fz = gz - k;
  const std::ptrdiff_t di = sx > 1 ? 1 : 0;
  if (sy <= 1) dj = 0;
  if (sz <= 1) dk = 0;
  const float* p = f + i + dj * j + dk * k;
  const auto at = [p](std::ptrdiff_t q) { return static_cast<double>(p[q]); };
  const double c00 = lerp(at(0), at(di), fx), c10 = lerp(at(dj), at(dj + di), fx);
  const double c01 = lerp(at(dk), at(dk + di), fx), c11 = lerp(at(dk + dj), at(dk + dj + di), fx);
  return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

// One component's non-face slots set to the nearest face (sx × sy × sz faces at f0 =
// slot (0, 0, 0)): first the row ends, then whole rows, then whole planes, so that each
// slot ends up with the face at its clamped coordinates.
void fillComponentGhosts(float* f0, int sx, int sy, int sz, std::ptrdiff_t dj, std::ptrdiff_t dk, int px, int py, int pz) {
  for (int k = 0; k < sz; ++k)
    for (int j = 0; j < sy; ++j) {
      float* row = f0 + dj * j + dk * k;
      row[-1] = row[0];
      for (int i = sx; i <= px - 2; ++i) row[i] = row[sx - 1];
    }
  const std::size_t rowBytes = sizeof(float) * static_cast<std::size_t>(px);
  for (int k = 0; k < sz; ++k) {
    float* plane = f0 - 1 + dk * k;
    std::memcpy(plane - dj, plane, rowBytes);
    for (int j = sy; j <= py - 2; ++j) std::memcpy(plane + dj * j, plane + dj * (sy - 1), rowBytes);
  }
  const std::size_t planeBytes = sizeof(float) * static_cast<std::size_t>(dk);
  float* first = f0 - 1 - dj;
  std::memcpy(first - dk, first, planeBytes);
  for (int k = sz; k <= pz - 2; ++k) std::memcpy(first + dk * k, first + dk * (sz - 1), planeBytes);
}

}  // namespace

void MacVelocity::resize(int cellsX, int cellsY, int cellsZ) {
  nx = cellsX;
  ny = cellsY;
  nz = cellsZ;
  sy = nx + 3;
  sz = sy * (ny + 3);
  const std::size_t slots = static_cast<std::size_t>(sz * (nz + 3));
  u.assign(slots, 0.0f);
  v.assign(slots, 0.0f);
  w.assign(slots, 0.0f);
}

void MacVelocity::fillGhosts() {
  fillComponentGhosts(u.data() + slot(0, 0, 0), nx + 1, ny, nz, sy, sz, nx + 3, ny + 3, nz + 3);
  fillComponentGhosts(v.data() + slot(0, 0, 0), nx, ny + 1, nz, sy, sz, nx + 3, ny + 3, nz + 3);
  fillComponentGhosts(w.data() + slot(0, 0, 0), nx, ny, nz + 1, sy, sz, nx + 3, ny + 3, nz + 3);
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
  const std::size_t o = slot(0, 0, 0);
  return Vec3(trilinear(u.data() + o, sy, sz, nx + 1, ny, nz, gx, gy - 0.5, gz - 0.5),
              trilinear(v.data() + o, sy, sz, nx, ny + 1, nz, gx - 0.5, gy, gz - 0.5),
              trilinear(w.data() + o, sy, sz, nx, ny, nz + 1, gx - 0.5, gy - 0.5, gz));
}

void MacVelocity::sample(std::span<const Vec3> points, std::span<Vec3> out) const {
  assert(points.size() == out.size());
  for (std::size_t n = 0; n < points.size(); ++n) out[n] = velocityAt(points[n]);
}

}  // namespace tako::fluid
