#pragma once
// fluid/Advection (private): the single-precision semi-Lagrangian kernel that
// WindField::advectNear runs over the ghost-padded lattice of the three velocity
// components (defined in WindField.cpp), declared here so that its test can call it.

#include <cstddef>

namespace tako::fluid {

/// The Courant ≤ 1 lookup (each face's value at x − dt·u(x), trilinear, the upwind
/// neighbour on each axis) for component `component` (0 = u, 1 = v, 2 = w) at `runs` runs
/// of n ≥ 8 consecutive lattice positions, the first from `first`, each the next lattice
/// row (sy) after the one before. U, V, W (m/s) share one lattice with strides 1, sy, sz
/// and a ghost layer on every side; tx, ty, tz are dt/h per axis (s/m). Writes out[t] for
/// every position t of the runs (m/s) and nothing else.
void advectLatticeRuns(int component, const float* U, const float* V, const float* W, std::ptrdiff_t sy, std::ptrdiff_t sz,
                       float tx, float ty, float tz, std::ptrdiff_t first, std::ptrdiff_t n, int runs, float* out);

}  // namespace tako::fluid
