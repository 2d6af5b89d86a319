#pragma once
// fluid/PressureSolver (private): the projection of a MAC velocity onto divergence-free
// fields with solid cells, Neumann (prescribed-velocity) and Dirichlet (outflow,
// p = 0) boundaries, solved by conjugate gradients with a modified incomplete
// Cholesky preconditioner, MIC(0) (Bridson, "Fluid Simulation for Computer
// Graphics", 2nd ed., §5.4; its row solves by a truncated Neumann series) plus a
// coarse space, warm-started from the previous step's pressure and started from the
// projection onto the last steps' corrections (Fischer 1998). Mixed precision: the
// pressure is double, the velocities (MacVelocity, single precision), the right-hand
// side, the residual and the CG iterations on each correction single; the solve stops
// at the tolerance or at the single-precision field's rounding floor; see docs/wind.md.

#include "tako/core/StateHash.h"
#include "tako/fluid/MacVelocity.h"
#include "tako/fluid/WindField.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tako::fluid {

/// What the projection's last pass leaves for the next step's advection: the field's
/// ghost slots filled (MacVelocity::fillGhosts) and each component's largest |value|
/// (m/s) over its faces, for the Courant test.
struct GhostedField {
  std::array<double, 3> maxAbsMps{};
  bool fresh = false;  ///< set by project() when it did both; the caller clears it
};

class PressureSolver {
 public:
  /// Sets up the operator for `layout`'s grid: solidCells[i + nx·(j + ny·k)] != 0
  /// marks a solid; outflowSides (−X, +X, −Y, +Y, −Z, +Z) get p = 0 outside.
  /// prescribed[c] (optional, per face of component c) marks faces whose velocity
  /// is set by the boundary each step: the gradient does not act on them.
  void configure(const MacVelocity& layout, const std::vector<std::uint8_t>& solidCells,
                 const std::array<bool, 6>& outflowSides,
                 const std::array<std::vector<std::uint8_t>, 3>& prescribed = {});
  /// Makes `vel` divergence-free in every fluid cell, to a residual of
  /// tolerance × (divergence before), and reports the work done.
  SolverStats project(MacVelocity& vel, double tolerance, int maxIterations);
  /// As project(), but first adds Σ_c inflowChange[c]·φ_c to the warm start, φ_c being
  /// the pressures of the inflow basis fields (see setInflowBasis): the part of the
  /// new divergence that comes from the changed inflow is then removed before the
  /// first iteration, and CG only has to clean up what advection changed.
  SolverStats project(MacVelocity& vel, double tolerance, int maxIterations, const Vec3& inflowChange);
  /// Solves, once, for the pressure φ_c that makes each basis field divergence-free:
  /// basis[c] holds the face values a unit inflow velocity component c puts on the
  /// domain (zero elsewhere). Call after configure().
  void setInflowBasis(const std::array<MacVelocity, 3>& basis);
  /// RMS of the discrete divergence (1/s) over fluid cells.
  double divergenceRms(const MacVelocity& vel) const;
  /// Fluid cells after removing isolated ones (same indexing as solidCells).
  const std::vector<std::uint8_t>& solidCells() const { return m_solid; }
  void hashInto(StateHash& h) const;

 private:
  std::size_t padded(int i, int j, int k) const {
    return static_cast<std::size_t>((i + 1) + m_px * ((j + 1) + m_py * (k + 1)));
  }
  void computeDivergence(const MacVelocity& vel, std::vector<double>& out) const;
  template <typename T>
  void stencil7(const T* d, const T* ox, const T* oy, const T* oz, const T* s, T* out) const;
  void applyA(const std::vector<double>& s, std::vector<double>& out) const;
  double dot(const std::vector<double>& a, const std::vector<double>& b) const;
  void addInflowResponse(const Vec3& amount);
  // Single-precision CG on A e = r (the correction to m_phi), see solve().
  // fluid6c: the preconditioner z = M⁻¹ r in two halves: the forward sweep and the
  // coarse solve (into m_fz and m_coarseRows; returns z·r), then the backward sweep with
  // CG's new direction s = z + β s (s = z on the first) and t = A s (returns s·t).
  double preconditionForward(const float* r);
  double preconditionedDirection(float beta, bool first);
  double updateCorrection(float alpha);  // e += α s, r −= α t; returns |r|²
  int solveCorrection(double target2, int maxIterations, bool fromHistory = false);
  // Projection of each step's residual onto the last steps' corrections (see project()).
  // (e goes into a slot by a swap of buffers: returns where it is now)
  const float* addToHistory();
  void clearHistory();
  // (rhs, r: b and b − A φ in double, for the tight solves of setInflowBasis)
  int solve(const std::vector<double>& rhs, std::vector<double>& r, double target2, int maxIterations, double& rNorm2);

  int m_nx = 0, m_ny = 0, m_nz = 0, m_px = 0, m_py = 0, m_pz = 0;
  std::size_t m_sy = 0, m_sz = 0;
  Vec3 m_cellM = Vec3::Ones();
  std::vector<std::uint8_t> m_solid;
  // Gradient masks on the MAC faces: 1 where the pressure gradient acts (fluid–fluid
  // faces and outflow faces of fluid cells), 0 at solid, wall and inflow faces.
  std::vector<double> m_uGrad, m_vGrad, m_wGrad;
  std::vector<float> m_uGradF, m_vGradF, m_wGradF, m_fluidF;
  // The operator on the padded cell grid: diagonal and the +X/+Y/+Z couplings (≥ 0).
  std::vector<double> m_diag, m_offX, m_offY, m_offZ, m_fluid;
  // The same operator and its MIC(0) factor in single precision, for the inner CG.
  std::vector<float> m_fDiag, m_fOffX, m_fOffY, m_fOffZ;
  std::vector<float> m_prec;  // MIC(0)'s diagonal; its other terms follow from it (preconditionForward)
  std::vector<float> m_rowScratch, m_chainScratch;  // one row with three zeros on either side
  void buildCoarse();
  void coarseSolve(const float* g, float* x);  // x = Ac⁻¹ g (fluid7cg: by the banded factor)
  // Two-level preconditioner: cells grouped into 4³ to 16³ aggregates; the coarse
  // operator Pᵀ A P (P piecewise constant on fluid cells) by its banded Cholesky factor.
  int m_bx = 1, m_by = 1, m_bz = 1, m_cx = 1, m_cy = 1, m_cz = 1;
  std::vector<int> m_aggregate;            // per padded cell, −1 for ghosts and solids
  // fluid7cg: Ac = L Lᵀ, banded (see buildCoarse): L's row a below the diagonal as
  // m_coarseW entries (columns a − W … a − 1), and 1 / L(a, a).
  int m_coarseW = 8;
  std::vector<float> m_coarseBand, m_coarseInvDiag;
  std::vector<float> m_coarseY;              // the substitutions' vector, after W zeros
  std::vector<float> m_coarseR, m_coarseX;   // coarse residual and correction
  std::vector<float> m_coarseRows;           // one row of nx per block row (j / m_by, k / m_bz), scratch
  // fluid5b: each axis's coupling 1/h², and the 8-cell blocks of the 7-point run where
  // some coupling between unknowns is not (see configure() and preconditionedDirection()).
  std::array<float, 3> m_fCouplings{};
  std::vector<std::uint8_t> m_generalBlock;
  // fluid6a: the cell rows (j + ny·k) holding such a cell, for the MIC(0) sweeps.
  std::vector<std::uint8_t> m_generalRow;
  // fluid5b: the block row of each fine row, without a division per row.
  std::vector<int> m_blockRowOfJ, m_blockRowOfK;  // j / m_by and m_cy·(k / m_bz)
  float* coarseRow(int j, int k) {
    return m_coarseRows.data() + static_cast<std::size_t>(m_nx) *
                                     static_cast<std::size_t>(m_blockRowOfJ[static_cast<std::size_t>(j)] +
                                                              m_blockRowOfK[static_cast<std::size_t>(k)]);
  }
  std::array<std::vector<float>, 3> m_basisPhi;
  // The inflow change whose response Σ_c change_c·φ_c is in m_phi now: the next step adds
  // only the difference to its own change (one pass instead of adding and removing).
  Vec3 m_pendingInflow = Vec3::Zero();
  std::array<std::vector<float>, 3> m_basisA;  // A φ_c
  bool m_tValid = false;                        // A m_phi = m_rhs − m_r (from the last gradient pass)
  // φ in double (its differences move the velocities); the right-hand side and the
  // residual single, like the field they are the divergence of.
  std::vector<double> m_phi, m_t;  // (m_t: A φ where it is recomputed, and scratch)
  std::vector<float> m_rhs, m_r;
  std::vector<float> m_rhsNext;  // the new right-hand side while the warm start reads the old (rhsAndWarmStart)
  // The last kHistory steps' corrections X_i as CG found them, with A X_i, and their
  // Gram matrix G_ij = X_iᵀ A X_j (round fluid9: not made A-orthogonal to each other, so
  // storing one costs one pass; the projection solves the small system instead);
  // m_histUsed marks the filled slots, m_histNext is the slot the next one replaces.
  // Six (round fluid9, same minutes, tako-bench-fluid): with 3, 4, 6 and 8 corrections
  // kept, 16³ flat-field took 100 / 100 / 99 / 102 µs a step (1.20 / 1.08 / 0.94 / 0.86 CG
  // iterations), hill 115 / 111 / 106 / 106 µs (1.77 / 1.46 / 1.10 / 0.92); 64³ hill
  // 11.1 / 11.0 / 9.9 / 10.5 ms (3.78 / 3.30 / 2.77 / 2.14), flat-field within the noise of
  // 8.1–9.9 ms for all four. Each one costs two float vectors of the grid, and reading them
  // in the projection's passes; past six that costs more than the iterations it saves.
  static constexpr int kHistory = 6;
  std::array<std::vector<float>, kHistory> m_histX, m_histAX;
  std::array<std::array<double, kHistory>, kHistory> m_gram{};
  std::array<bool, kHistory> m_histUsed{};
  int m_histNext = 0;
  // The projection's coefficients g (G g = Xᵀ r) for the residual in m_r; 0 for a slot
  // left out (unused, or numerically in the span of newer ones).
  std::array<float, kHistory> projectionCoefficients(const std::array<double, kHistory>& xr) const;
  // X_iᵀ m_r, when the pass that wrote m_r took them (rhsAndWarmStart): solveCorrection's
  // projection then skips its first pass; it clears the flag.
  std::array<double, kHistory> m_histXr{};
  bool m_histXrFresh = false;
  // From how many cells of the padded grid the warm start takes those dots (see
  // rhsAndWarmStart; the tests move it to run both paths on one grid).
  std::size_t m_fusedDotsFromCells = std::size_t{1} << 16;

 public:
  /// The grid size (padded cells) from which the warm start takes the history
  /// projection's dots itself (default 2¹⁶); for tests of both paths.
  void setFusedDotsFromCells(std::size_t cells) { m_fusedDotsFromCells = cells; }

 private:
  std::vector<float> m_fr, m_fz, m_fs, m_ft, m_fe;  // the inner CG's residual, z, direction, A·direction, correction
  std::vector<float> m_zRing;  // fluid6c: z, two planes and a plane of zeros (preconditionedDirection)
  std::size_t m_fluidCount = 0;

  // fluid5a: project()'s passes outside the CG iterations, fused (ProjectPasses.cpp).
 public:
  /// The next project() also fills the field's ghosts and its maxima into `ghosts` (then
  /// forgets the pointer); nullptr: it does not.
  void setGhostedField(GhostedField* ghosts) { m_ghosts = ghosts; }

 private:
  GhostedField* m_ghosts = nullptr;
  // out = −∇·u on the fluid cells; returns |out|² (summed in double).
  double negDivergenceNorm2(const MacVelocity& vel, std::vector<float>& out) const;
  // What the single-precision field can carry at least: an upper estimate of |∇·u|² over
  // the fluid cells from rounding each face value to float (set by the gradient pass).
  double m_floor2 = 0.0;
  // addInflowResponse(amount), then m_r = m_rhs − A φ with A φ computed; returns |m_r|².
  double warmStartResidual(const Vec3& amount);
  // fluid6a: with A φ = m_rhs − m_r (m_tValid): m_rhs = −∇·u (returns its |·|²), then
  // φ += Σ_c amount_c·φ_c, A φ with it, m_r = m_rhs − A φ (|m_r|² into rNorm2).
  double rhsAndWarmStart(const MacVelocity& vel, const Vec3& amount, double& rNorm2);
  // u ← u − ∇p on the faces where the gradient acts, then m_r = −∇·u (measured afresh),
  // m_floor2 and the ghosts; returns |m_r|².
  // With `add`: first p += add (in the pass, row by row; fluid6a).
  double gradientAndResidual(MacVelocity& vel, double* p, const float* add = nullptr);
  std::vector<double> m_correction;  // a later round's correction, widened to double
};

}  // namespace tako::fluid
