// The single-precision advection kernel (engine/fluid/src/Advection.h) against a plain
// one-face-at-a-time lookup: the kernel takes eight faces at a time and, when all eight
// have the same upwind side along x or z, loads only that side (a branch per block), so
// every mix of sides within a block must still give each face its own upwind values.

#include "../../engine/fluid/src/Advection.h"
#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tako::fluid {
namespace {

// The lookup of sampleNear (WindField.cpp) in single precision, one face at a time, in
// the order the kernel promises: the face's velocity (its own component, the average of
// four faces of each other one), then the upwind rows chosen and interpolated along x, y, z.
float referenceLookup(int c, const float* U, const float* V, const float* W, std::ptrdiff_t sy, std::ptrdiff_t sz, float tx,
                      float ty, float tz, std::ptrdiff_t t) {
  const float* F = c == 0 ? U : c == 1 ? V : W;
  const std::ptrdiff_t back = c == 0 ? 1 : c == 1 ? sy : sz;
  const auto avg = [&](const float* A, std::ptrdiff_t across) {
    return 0.25f * (A[t - back] + A[t] + A[t - back + across] + A[t + across]);
  };
  const float vx = c == 0 ? U[t] : avg(U, 1);
  const float vy = c == 1 ? V[t] : avg(V, sy);
  const float vz = c == 2 ? W[t] : avg(W, sz);
  const float dx = -tx * vx, dy = -ty * vy, dz = -tz * vz;
  const std::ptrdiff_t ox = dx < 0.0f ? -1 : 1, oy = dy < 0.0f ? -sy : sy, oz = dz < 0.0f ? -sz : sz;
  const float wx = std::abs(dx), wy = std::abs(dy), wz = std::abs(dz);
  const float* p = F + t;
  const float c00 = p[0] + wx * (p[ox] - p[0]);
  const float c10 = p[oy] + wx * (p[oy + ox] - p[oy]);
  const float c01 = p[oz] + wx * (p[oz + ox] - p[oz]);
  const float c11 = p[oz + oy] + wx * (p[oz + oy + ox] - p[oz + oy]);
  const float c0 = c00 + wy * (c10 - c00);
  const float c1 = c01 + wy * (c11 - c01);
  return c0 + wz * (c1 - c0);
}

struct Lattice {
  int px = 0;
  std::ptrdiff_t sy = 0, sz = 0;
  std::vector<float> U, V, W;
};

// A lattice of n + 3 slots per axis whose velocities have the given mean (m/s) plus a
// uniform spread of ±spread (so the signs mix within blocks when spread > |mean|).
Lattice makeLattice(int n, const float mean[3], float spread, Rng& rng) {
  Lattice L;
  L.px = n + 3;
  L.sy = L.px;
  L.sz = L.sy * L.px;
  const std::size_t size = static_cast<std::size_t>(L.sz) * static_cast<std::size_t>(L.px);
  std::vector<float>* comps[3] = {&L.U, &L.V, &L.W};
  for (int c = 0; c < 3; ++c) {
    comps[c]->resize(size);
    for (float& x : *comps[c]) x = mean[c] + spread * static_cast<float>(rng.uniform(-1.0, 1.0));
  }
  return L;
}

// Runs the kernel over every interior plane of the lattice, as plane runs (ghost columns
// included) and as row runs, and compares each written face with the reference, bit for
// bit: the kernel's picks select values and its arithmetic is the reference's, operation
// for operation, so any difference is a wrong upwind value (no tolerance).
void expectKernelMatchesReference(int n, const float mean[3], float spread, std::uint64_t seed) {
  Rng rng(seed);
  const Lattice L = makeLattice(n, mean, spread, rng);
  // Cells of 3.9 × 1.9 × 3.9 m and 10 ms, as the default box at 16³; a spread of a few
  // m/s keeps the Courant number far below 1.
  const float tx = 0.01f / 3.9f, ty = 0.01f / 1.9f, tz = 0.01f / 3.9f;
  for (int c = 0; c < 3; ++c) {
    for (int runsPerPlane : {1, 0}) {
      std::vector<float> out(L.U.size(), std::nanf(""));
      std::vector<std::uint8_t> written(L.U.size(), 0);
      for (int k = 1; k < L.px - 1; ++k) {
        const std::ptrdiff_t first = 1 + L.sy + L.sz * k;
        if (runsPerPlane == 1) {
          const std::ptrdiff_t count = (L.px - 3) * L.sy + (L.px - 2);
          advectLatticeRuns(c, L.U.data(), L.V.data(), L.W.data(), L.sy, L.sz, tx, ty, tz, first, count, 1, out.data());
          for (std::ptrdiff_t t = first; t < first + count; ++t) written[static_cast<std::size_t>(t)] = 1;
        } else {
          const std::ptrdiff_t count = L.px - 2;
          advectLatticeRuns(c, L.U.data(), L.V.data(), L.W.data(), L.sy, L.sz, tx, ty, tz, first, count, L.px - 2, out.data());
          for (int j = 0; j < L.px - 2; ++j)
            for (std::ptrdiff_t t = first + j * L.sy; t < first + j * L.sy + count; ++t) written[static_cast<std::size_t>(t)] = 1;
        }
      }
      int wrong = 0;
      for (std::size_t t = 0; t < out.size(); ++t) {
        if (written[t] == 0) {
          EXPECT_TRUE(std::isnan(out[t])) << "wrote outside its runs at " << t;
          continue;
        }
        const float expected = referenceLookup(c, L.U.data(), L.V.data(), L.W.data(), L.sy, L.sz, tx, ty, tz,
                                               static_cast<std::ptrdiff_t>(t));
        if (out[t] != expected && wrong++ < 5)
          ADD_FAILURE() << "component " << c << " at " << t << ": " << out[t] << " instead of " << expected;
      }
      EXPECT_EQ(wrong, 0) << "component " << c << (runsPerPlane == 1 ? ", plane runs" : ", row runs");
    }
  }
}

TEST(AdvectionKernel, UniformSidesMatchTheFaceByFaceLookup) {
  const float mean[3] = {6.0f, 0.4f, -0.3f};  // every lane upwind to −x, −y, +z
  expectKernelMatchesReference(16, mean, 0.2f, 1);
  const float back[3] = {-5.0f, -0.5f, 0.6f};  // the wind the other way
  expectKernelMatchesReference(16, back, 0.2f, 2);
}

TEST(AdvectionKernel, MixedSidesWithinABlockMatchTheFaceByFaceLookup) {
  // Signs that change from face to face on one axis at a time, then on all three.
  const float mixedY[3] = {6.0f, 0.0f, 0.5f};
  expectKernelMatchesReference(16, mixedY, 0.4f, 3);
  const float mixedZ[3] = {6.0f, 0.5f, 0.0f};
  expectKernelMatchesReference(16, mixedZ, 0.4f, 4);
  const float mixedX[3] = {0.0f, 0.5f, 0.5f};
  expectKernelMatchesReference(16, mixedX, 0.4f, 5);
  const float mixedAll[3] = {0.0f, 0.0f, 0.0f};
  expectKernelMatchesReference(16, mixedAll, 3.0f, 6);
  // Rows that are not whole blocks (the last block overlaps the one before).
  expectKernelMatchesReference(21, mixedAll, 3.0f, 7);
}

}  // namespace
}  // namespace tako::fluid
