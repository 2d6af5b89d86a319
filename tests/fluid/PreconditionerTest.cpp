// The pressure solver (engine/fluid/src/PressureSolver, private) against an independent
// direct solve: the projected velocity must be u* − ∇φ with φ from a dense solve of the
// same Poisson problem assembled here from its definition (solids, outflow sides,
// prescribed faces), whatever path the preconditioner and the 7-point product take
// (rows of whole four-cell blocks or not, constant couplings or not).

#include "../../engine/fluid/src/PressureSolver.h"

#include "tako/core/Rng.h"
#include "tako/fluid/MacVelocity.h"

#include "TestEnvironments.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tako::fluid {
namespace {

struct Problem {
  MacVelocity vel;
  std::vector<std::uint8_t> solid;
  std::array<bool, 6> outflow{};
  std::array<std::vector<std::uint8_t>, 3> prescribed;
};

// A box of nx × 8 × 8 cells of 2 × 1 × 2 m (the default boxes' h_y = h_x / 2), open
// (p = 0) on +X and +Z, closed elsewhere; a few ground cells solid; a block of u-faces
// between fluid cells prescribed (so some couplings between unknowns are 0); a random
// velocity.
Problem makeProblem(int nx, std::uint64_t seed) {
  Problem p;
  const int ny = 8, nz = 8;
  p.vel.resize(nx, ny, nz);
  p.vel.cellM = Vec3(2.0, 1.0, 2.0);
  p.solid.assign(static_cast<std::size_t>(nx * ny * nz), 0);
  for (int k = 0; k < nz; ++k)
    for (int i = 2; i < nx - 2; ++i)
      if ((i + k) % 3 == 0) p.solid[static_cast<std::size_t>(i + nx * (0 + ny * k))] = 1;
  p.outflow = {false, true, false, false, false, true};
  p.prescribed[0].assign(p.vel.u.size(), 0);
  p.prescribed[1].assign(p.vel.v.size(), 0);
  p.prescribed[2].assign(p.vel.w.size(), 0);
  for (int k = 2; k <= 4; ++k)
    for (int j = 3; j <= 5; ++j) p.prescribed[0][p.vel.uIndex(nx / 2, j, k)] = 1;
  Rng rng(seed);
  for (auto* c : {&p.vel.u, &p.vel.v, &p.vel.w})
    for (float& x : *c) x = static_cast<float>(rng.uniform(-1.0, 1.0));
  return p;
}

// Whether the pressure gradient acts on a face between cells a and b (either may be
// outside the box: -1), from the problem's definition alone.
struct Definition {
  const Problem& p;
  bool fluid(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < p.vel.nx && j < p.vel.ny && k < p.vel.nz &&
           p.solid[static_cast<std::size_t>(i + p.vel.nx * (j + p.vel.ny * k))] == 0;
  }
  // axis 0/1/2, face index (i, j, k) in that component's layout.
  bool open(int axis, int i, int j, int k) const {
    const std::array<int, 3> lo{axis == 0 ? i - 1 : i, axis == 1 ? j - 1 : j, axis == 2 ? k - 1 : k};
    const int n = axis == 0 ? p.vel.nx : axis == 1 ? p.vel.ny : p.vel.nz;
    const int at = axis == 0 ? i : axis == 1 ? j : k;
    const std::size_t q = axis == 0 ? p.vel.uIndex(i, j, k) : axis == 1 ? p.vel.vIndex(i, j, k) : p.vel.wIndex(i, j, k);
    if (p.prescribed[static_cast<std::size_t>(axis)][q] != 0) return false;
    if (at == 0) return p.outflow[static_cast<std::size_t>(2 * axis)] && fluid(i, j, k);
    if (at == n) return p.outflow[static_cast<std::size_t>(2 * axis + 1)] && fluid(lo[0], lo[1], lo[2]);
    return fluid(i, j, k) && fluid(lo[0], lo[1], lo[2]);
  }
};

// u* − ∇φ with φ the exact solution of A φ = −∇·u* over the fluid cells.
MacVelocity directProjection(const Problem& p) {
  const Definition def{p};
  const int nx = p.vel.nx, ny = p.vel.ny, nz = p.vel.nz;
  const Vec3 h = p.vel.cellM;
  std::vector<int> unknown(static_cast<std::size_t>(nx * ny * nz), -1);
  int count = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (def.fluid(i, j, k)) unknown[static_cast<std::size_t>(i + nx * (j + ny * k))] = count++;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(count, count);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(count);
  const auto id = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return -1;
    return unknown[static_cast<std::size_t>(i + nx * (j + ny * k))];
  };
  // Each open face couples its two cells (or one cell to the ambient p = 0 outside).
  const auto face = [&](int axis, int i, int j, int k) {
    if (!def.open(axis, i, j, k)) return;
    const double w = 1.0 / (h[axis] * h[axis]);
    const int hi = id(i, j, k);
    const int lo = id(axis == 0 ? i - 1 : i, axis == 1 ? j - 1 : j, axis == 2 ? k - 1 : k);
    for (int c : {lo, hi})
      if (c >= 0) a(c, c) += w;
    if (lo >= 0 && hi >= 0) {
      a(lo, hi) -= w;
      a(hi, lo) -= w;
    }
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i) face(0, i, j, k);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i) face(1, i, j, k);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) face(2, i, j, k);
  // b = −∇·u* over the fluid cells (every face counts: prescribed ones carry their value).
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = id(i, j, k);
        if (c < 0) continue;
        const auto d = [](float x) { return static_cast<double>(x); };
        const double div = (d(p.vel.u[p.vel.uIndex(i + 1, j, k)]) - d(p.vel.u[p.vel.uIndex(i, j, k)])) / h.x() +
                           (d(p.vel.v[p.vel.vIndex(i, j + 1, k)]) - d(p.vel.v[p.vel.vIndex(i, j, k)])) / h.y() +
                           (d(p.vel.w[p.vel.wIndex(i, j, k + 1)]) - d(p.vel.w[p.vel.wIndex(i, j, k)])) / h.z();
        b(c) = -div;
      }
  const Eigen::VectorXd phi = a.ldlt().solve(b);
  const auto phiAt = [&](int i, int j, int k) {
    const int c = id(i, j, k);
    return c >= 0 ? phi(c) : 0.0;
  };
  MacVelocity out = p.vel;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i)
        if (def.open(0, i, j, k)) out.u[out.uIndex(i, j, k)] -= static_cast<float>((phiAt(i, j, k) - phiAt(i - 1, j, k)) / h.x());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (def.open(1, i, j, k)) out.v[out.vIndex(i, j, k)] -= static_cast<float>((phiAt(i, j, k) - phiAt(i, j - 1, k)) / h.y());
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (def.open(2, i, j, k)) out.w[out.wIndex(i, j, k)] -= static_cast<float>((phiAt(i, j, k) - phiAt(i, j, k - 1)) / h.z());
  return out;
}

double maxDifference(const MacVelocity& a, const MacVelocity& b) {
  // (Faces only: the ghost slots around them are advection's, filled by the solver.)
  double worst = 0.0;
  const auto d = [&](float x, float y) { worst = std::max(worst, std::abs(static_cast<double>(x) - static_cast<double>(y))); };
  for (int k = 0; k < a.nz; ++k)
    for (int j = 0; j < a.ny; ++j)
      for (int i = 0; i <= a.nx; ++i) d(a.u[a.uIndex(i, j, k)], b.u[b.uIndex(i, j, k)]);
  for (int k = 0; k < a.nz; ++k)
    for (int j = 0; j <= a.ny; ++j)
      for (int i = 0; i < a.nx; ++i) d(a.v[a.vIndex(i, j, k)], b.v[b.vIndex(i, j, k)]);
  for (int k = 0; k <= a.nz; ++k)
    for (int j = 0; j < a.ny; ++j)
      for (int i = 0; i < a.nx; ++i) d(a.w[a.wIndex(i, j, k)], b.w[b.wIndex(i, j, k)]);
  return worst;
}

// 12 cells per row: the MIC(0) sweeps' register path (rows of whole four-cell blocks);
// 10: the general path. Both with a block of prescribed faces between unknowns, where the
// 7-point product falls back from its constant couplings.
TEST(PressureSolver, MatchesADirectSolveOnBothRowPaths) {
  for (int nx : {12, 10}) {
    Problem p = makeProblem(nx, 11);
    const MacVelocity expected = directProjection(p);
    PressureSolver solver;
    solver.configure(p.vel, p.solid, p.outflow, p.prescribed);
    // 1e-10 of the divergence: the velocities then differ from the exact projection by
    // ~1e-10 × the condition number (≈ 1e3 on this grid) × O(1) m/s, far below 1e-6.
    const SolverStats stats = solver.project(p.vel, 1e-10, 10000);
    EXPECT_GT(stats.iterations, 0) << nx;
    // The single-precision field cannot carry less divergence than its own rounding makes
    // (residualFloorRms: 2⁻²³/√12 of each component's largest speed over h, per face),
    // so the solve ends at that floor; for these O(1) m/s fields it is ~1e-7 of the
    // divergence before, and the velocities still match the exact projection below.
    EXPECT_LE(stats.residualAfterRms, std::max(1e-10 * stats.residualBeforeRms, stats.residualFloorRms)) << nx;
    EXPECT_LT(stats.residualFloorRms, 1e-6 * stats.residualBeforeRms) << nx;
    EXPECT_LT(maxDifference(p.vel, expected), 1e-6) << nx;
    // The residual it reports is the divergence left, measured afresh in double, to the
    // rounding of its own single-precision measurement (test::divergenceRoundingRms).
    EXPECT_NEAR(solver.divergenceRms(p.vel), stats.residualAfterRms,
                test::divergenceRoundingRms(p.vel, [&](int i, int j, int k) { return solver.solidCells()[static_cast<std::size_t>(i + nx * (j + p.vel.ny * k))] != 0; }) + 1e-15)
        << nx;
  }
}

// The step's own tolerance, repeated with changing right-hand sides (so the projection
// onto earlier corrections is used), stays within its bound and near the exact answer.
TEST(PressureSolver, RepeatedSolvesAtTheStepToleranceStayWithinIt) {
  Problem p = makeProblem(12, 5);
  PressureSolver solver;
  solver.configure(p.vel, p.solid, p.outflow, p.prescribed);
  Rng rng(3);
  for (int step = 0; step < 8; ++step) {
    // A small change of the field, as advection makes between steps.
    for (auto* c : {&p.vel.u, &p.vel.v, &p.vel.w})
      for (float& x : *c) x += static_cast<float>(0.05 * rng.uniform(-1.0, 1.0));
    const MacVelocity expected = directProjection(p);
    const SolverStats stats = solver.project(p.vel, 1e-3, 1000);
    EXPECT_LE(stats.residualAfterRms, 1e-3 * stats.residualBeforeRms) << step;
    // A 1e-3 solve leaves the velocity within 1.4e-3 m/s of the exact projection on the
    // first step (the whole random divergence to remove) and within 1e-4 m/s after
    // (measured); 1e-2 m/s is a bound that a wrong operator or preconditioner (CG
    // converging to another problem, differences of O(0.1–1) m/s) would exceed.
    EXPECT_LT(maxDifference(p.vel, expected), 1e-2) << step;
  }
}

// The history projection's dots X_iᵀ r, taken by the warm start's pass on large grids and
// by a pass of their own on small ones: both paths, on one grid and one sequence of solves,
// must give the same projection (to float rounding), so the same CG.
TEST(PressureSolver, WarmStartDotsMatchTheirOwnPass) {
  Problem fused = makeProblem(12, 5);
  Problem separate = fused;
  PressureSolver a, b;
  a.configure(fused.vel, fused.solid, fused.outflow, fused.prescribed);
  b.configure(separate.vel, separate.solid, separate.outflow, separate.prescribed);
  a.setFusedDotsFromCells(0);
  b.setFusedDotsFromCells(static_cast<std::size_t>(-1));
  Rng rng(4);
  int iterations = 0;
  for (int step = 0; step < 10; ++step) {
    for (int c = 0; c < 3; ++c) {
      auto& fa = c == 0 ? fused.vel.u : c == 1 ? fused.vel.v : fused.vel.w;
      auto& fb = c == 0 ? separate.vel.u : c == 1 ? separate.vel.v : separate.vel.w;
      for (std::size_t q = 0; q < fa.size(); ++q) {
        const float dx = static_cast<float>(0.05 * rng.uniform(-1.0, 1.0));
        fa[q] += dx;
        fb[q] += dx;
      }
    }
    const SolverStats sa = a.project(fused.vel, 1e-3, 1000);
    const SolverStats sb = b.project(separate.vel, 1e-3, 1000);
    iterations += sa.iterations;
    EXPECT_EQ(sa.iterations, sb.iterations) << step;
    EXPECT_NEAR(sa.residualAfterRms, sb.residualAfterRms, 1e-3 * sb.residualAfterRms) << step;
    // The dots differ only in their summation order (a relative 1e-6 at most over ~1000
    // cells in float), and so do the projections' coefficients: the fields then differ
    // by far less than the 1e-3 solves' own error (≈ 1e-4 m/s after the first step, see
    // above), which is what a wrong dot would leave (another start, another stop).
    EXPECT_LT(maxDifference(fused.vel, separate.vel), 1e-5) << step;
  }
  EXPECT_GT(iterations, 0);
}

}  // namespace
}  // namespace tako::fluid
