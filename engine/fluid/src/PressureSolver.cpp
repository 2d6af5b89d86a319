#include "PressureSolver.h"

#include "Simd.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tako::fluid {

namespace {
// Σ a[t]·b[t] for t in [from, to), with four partial sums so the adds do not wait on each other.
double dotRange(const double* a, const double* b, int from, int to) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int t = from;
  for (; t + 4 <= to; t += 4) {
    s0 += a[t] * b[t];
    s1 += a[t + 1] * b[t + 1];
    s2 += a[t + 2] * b[t + 2];
    s3 += a[t + 3] * b[t + 3];
  }
  for (; t < to; ++t) s0 += a[t] * b[t];
  return (s0 + s1) + (s2 + s3);
}
// MIC(0) parameters (Bridson 2015, §5.4): the tuning τ and the safety fallback σ.
// Bridson suggests τ = 0.97; on our warm-started, anisotropic (h_y = h_x / 2) systems
// τ = 0.93 needs fewer iterations: 3.1 instead of 4.5 per step at 16³ flat-field, 3.2
// instead of 3.4 over the hill, 5.0 instead of 5.2 at 32³, the same at 64³
// (tako-bench-fluid, τ swept over 0–1; τ = 1, plain MIC, needs 12).
constexpr double kMicTau = 0.93;
constexpr double kMicSigma = 0.25;
}  // namespace

void PressureSolver::configure(const MacVelocity& g, const std::vector<std::uint8_t>& solidCells,
                               const std::array<bool, 6>& outflow,
                               const std::array<std::vector<std::uint8_t>, 3>& prescribed) {
  m_nx = g.nx;
  m_ny = g.ny;
  m_nz = g.nz;
  m_px = m_nx + 2;
  m_py = m_ny + 2;
  m_pz = m_nz + 2;
  m_sy = static_cast<std::size_t>(m_px);
  m_sz = static_cast<std::size_t>(m_px * m_py);
  m_cellM = g.cellM;
  m_solid = solidCells;
  const std::size_t n = static_cast<std::size_t>(m_px * m_py * m_pz);
  const auto cell = [&](int i, int j, int k) { return static_cast<std::size_t>(i + m_nx * (j + m_ny * k)); };

  // Why: a fluid cell whose six faces are all closed has no equation (its pressure is
  // undetermined); it cannot exchange air with anything, so it is treated as solid.
  // Heightfield terrain cannot enclose a pocket (each column is solid below, fluid
  // above, and the top layer is fluid), so one pass suffices.
  const auto fluidAt = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < m_nx && j < m_ny && k < m_nz && m_solid[cell(i, j, k)] == 0;
  };
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i) {
        if (!fluidAt(i, j, k)) continue;
        const bool open = fluidAt(i - 1, j, k) || fluidAt(i + 1, j, k) || fluidAt(i, j - 1, k) || fluidAt(i, j + 1, k) ||
                          fluidAt(i, j, k - 1) || fluidAt(i, j, k + 1) || (i == 0 && outflow[0]) ||
                          (i == m_nx - 1 && outflow[1]) || (j == 0 && outflow[2]) || (j == m_ny - 1 && outflow[3]) ||
                          (k == 0 && outflow[4]) || (k == m_nz - 1 && outflow[5]);
        if (!open) m_solid[cell(i, j, k)] = 1;
      }

  // Why: the gradient acts on faces between two fluid cells, and on the outflow
  // faces of fluid cells (the outside pressure is the ambient p = 0).
  const auto gradMask = [&](bool aFluid, bool bFluid, bool boundaryA, bool boundaryB, bool outA, bool outB) {
    if (boundaryA) return (outA && bFluid) ? 1.0 : 0.0;
    if (boundaryB) return (outB && aFluid) ? 1.0 : 0.0;
    return (aFluid && bFluid) ? 1.0 : 0.0;
  };
  m_uGrad.assign(g.u.size(), 0.0);
  m_vGrad.assign(g.v.size(), 0.0);
  m_wGrad.assign(g.w.size(), 0.0);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i <= m_nx; ++i)
        m_uGrad[g.uIndex(i, j, k)] = gradMask(fluidAt(i - 1, j, k), fluidAt(i, j, k), i == 0, i == m_nx, outflow[0], outflow[1]);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j <= m_ny; ++j)
      for (int i = 0; i < m_nx; ++i)
        m_vGrad[g.vIndex(i, j, k)] = gradMask(fluidAt(i, j - 1, k), fluidAt(i, j, k), j == 0, j == m_ny, outflow[2], outflow[3]);
  for (int k = 0; k <= m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i)
        m_wGrad[g.wIndex(i, j, k)] = gradMask(fluidAt(i, j, k - 1), fluidAt(i, j, k), k == 0, k == m_nz, outflow[4], outflow[5]);

  std::array<std::vector<double>*, 3> masks{&m_uGrad, &m_vGrad, &m_wGrad};
  const std::array<std::vector<double>, 3> open{m_uGrad, m_vGrad, m_wGrad};
  for (std::size_t c = 0; c < 3; ++c)
    if (prescribed[c].size() == masks[c]->size())
      for (std::size_t q = 0; q < prescribed[c].size(); ++q)
        if (prescribed[c][q] != 0) (*masks[c])[q] = 0.0;
  // The 7-point operator A = −∇² (scaled pressure φ = p·dt/ρ, so u ← u − ∇φ):
  // A_cc = Σ open faces 1/h², A_cn = −1/h² for each fluid neighbour n.
  const double ix2 = 1.0 / (m_cellM.x() * m_cellM.x());
  const double iy2 = 1.0 / (m_cellM.y() * m_cellM.y());
  const double iz2 = 1.0 / (m_cellM.z() * m_cellM.z());
  m_diag.assign(n, 0.0);
  m_offX.assign(n, 0.0);
  m_offY.assign(n, 0.0);
  m_offZ.assign(n, 0.0);
  m_fluid.assign(n, 0.0);
  m_fluidCount = 0;
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i) {
        if (!fluidAt(i, j, k)) continue;
        const std::size_t c = padded(i, j, k);
        m_diag[c] = ix2 * (m_uGrad[g.uIndex(i, j, k)] + m_uGrad[g.uIndex(i + 1, j, k)]) +
                    iy2 * (m_vGrad[g.vIndex(i, j, k)] + m_vGrad[g.vIndex(i, j + 1, k)]) +
                    iz2 * (m_wGrad[g.wIndex(i, j, k)] + m_wGrad[g.wIndex(i, j, k + 1)]);
        if (i + 1 < m_nx) m_offX[c] = ix2 * m_uGrad[g.uIndex(i + 1, j, k)];
        if (j + 1 < m_ny) m_offY[c] = iy2 * m_vGrad[g.vIndex(i, j + 1, k)];
        if (k + 1 < m_nz) m_offZ[c] = iz2 * m_wGrad[g.wIndex(i, j, k + 1)];
        // Why: a cell whose faces are all prescribed (the inflow plane, made
        // divergence-free by its boundary condition) has no unknown pressure.
        if (m_diag[c] > 0.0) {
          m_fluid[c] = 1.0;
          ++m_fluidCount;
        }
      }

  // MIC(0) factor (Bridson 2015, Fig. 5.7), in natural order; ghost cells stay 0.
  m_prec.assign(n, 0.0);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i) {
        const std::size_t c = padded(i, j, k);
        if (m_fluid[c] == 0.0) continue;
        const std::size_t a = c - 1, b = c - m_sy, d = c - m_sz;
        const double pa = m_prec[a], pb = m_prec[b], pd = m_prec[d];
        double e = m_diag[c] - (m_offX[a] * pa) * (m_offX[a] * pa) - (m_offY[b] * pb) * (m_offY[b] * pb) -
                   (m_offZ[d] * pd) * (m_offZ[d] * pd) -
                   kMicTau * (m_offX[a] * (m_offY[a] + m_offZ[a]) * pa * pa + m_offY[b] * (m_offX[b] + m_offZ[b]) * pb * pb +
                              m_offZ[d] * (m_offX[d] + m_offY[d]) * pd * pd);
        if (e < kMicSigma * m_diag[c]) e = m_diag[c];
        m_prec[c] = 1.0 / std::sqrt(e);
      }
  m_mx.assign(n, 0.0);
  m_my.assign(n, 0.0);
  m_mz.assign(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    m_mx[c] = m_offX[c] * m_prec[c];
    m_my[c] = m_offY[c] * m_prec[c];
    m_mz[c] = m_offZ[c] * m_prec[c];
  }
  m_chainForward.assign(n, 0.0);
  m_chainBackward.assign(n, 0.0);
  for (std::size_t c = 1; c < n; ++c) {
    m_chainForward[c] = m_mx[c - 1] * m_prec[c];
    m_chainBackward[c] = m_mx[c] * m_prec[c];
  }
  for (auto* v : {&m_rhs, &m_r, &m_z, &m_s, &m_t, &m_q}) v->assign(n, 0.0);
  // The rows of each anti-diagonal j + k = d, for the preconditioner's wavefront sweeps.
  m_wavefrontRows.clear();
  m_wavefrontStart.assign(1, 0);
  for (int d = 0; d <= m_ny + m_nz - 2; ++d) {
    for (int k = std::max(0, d - (m_ny - 1)); k <= std::min(d, m_nz - 1); ++k) m_wavefrontRows.push_back(padded(0, d - k, k));
    m_wavefrontStart.push_back(m_wavefrontRows.size());
  }
  buildCoarse();
  // Why: keep the warm start across re-configuration only when the grid is unchanged.
  if (m_phi.size() != n) m_phi.assign(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) m_phi[c] *= m_fluid[c];
}

void PressureSolver::buildCoarse() {
  // Why: MIC(0) removes the high-frequency error fast but the smoothest modes (a
  // pressure that varies across the whole domain, as an inflow change needs) slowly;
  // a coarse space of piecewise-constant aggregates handles exactly those (an
  // additive two-level Schwarz preconditioner; Toselli & Widlund 2005, ch. 2).
  // Aggregates per axis: as many as keep the dense coarse solve (≈ nc² operations)
  // near a tenth of a fine iteration (≈ 15 operations per cell): nc ≈ √(1.4·N),
  // capped at 10³ so the factor stays a few megabytes. 16³ → 4³, 64³ → 8³, 128³ → 10³.
  const double cells = static_cast<double>(m_nx) * m_ny * m_nz;
  const int perAxis = std::clamp(static_cast<int>(std::lround(std::cbrt(std::sqrt(1.4 * cells)))), 1, 10);
  m_bx = std::max(1, (m_nx + perAxis - 1) / perAxis);
  m_by = std::max(1, (m_ny + perAxis - 1) / perAxis);
  m_bz = std::max(1, (m_nz + perAxis - 1) / perAxis);
  m_cx = (m_nx + m_bx - 1) / m_bx;
  m_cy = (m_ny + m_by - 1) / m_by;
  m_cz = (m_nz + m_bz - 1) / m_bz;
  const int nc = m_cx * m_cy * m_cz;
  // Ghosts and solids map to a dummy coarse slot nc whose correction stays zero.
  m_aggregate.assign(m_diag.size(), nc);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i) {
        const std::size_t c = padded(i, j, k);
        if (m_fluid[c] != 0.0) m_aggregate[c] = i / m_bx + m_cx * (j / m_by + m_cy * (k / m_bz));
      }
  // Ac = Pᵀ A P, assembled from the 7-point stencil directly.
  std::vector<double> ac(static_cast<std::size_t>(nc * nc), 0.0);
  const auto addEntry = [&](int a, int b, double value) {
    if (a < nc && b < nc) ac[static_cast<std::size_t>(a * nc + b)] += value;
  };
  for (std::size_t c = 0; c < m_diag.size(); ++c) {
    const int a = m_aggregate[c];
    if (a == nc) continue;
    addEntry(a, a, m_diag[c]);
    const std::array<std::pair<std::size_t, double>, 3> up{{{c + 1, m_offX[c]}, {c + m_sy, m_offY[c]}, {c + m_sz, m_offZ[c]}}};
    for (const auto& [d, off] : up) {
      if (off == 0.0) continue;
      addEntry(a, m_aggregate[d], -off);
      addEntry(m_aggregate[d], a, -off);
    }
  }
  for (int a = 0; a < nc; ++a)
    if (ac[static_cast<std::size_t>(a * nc + a)] == 0.0) ac[static_cast<std::size_t>(a * nc + a)] = 1.0;
  // Dense Cholesky (the coarse matrix is SPD: every aggregate reaches an outflow).
  m_coarseL.assign(ac.size(), 0.0);
  for (int r = 0; r < nc; ++r)
    for (int q = 0; q <= r; ++q) {
      double sum = ac[static_cast<std::size_t>(r * nc + q)];
      const double* lr = m_coarseL.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(nc);
      const double* lq = m_coarseL.data() + static_cast<std::size_t>(q) * static_cast<std::size_t>(nc);
      for (int t = 0; t < q; ++t) sum -= lr[t] * lq[t];
      if (r == q) m_coarseL[static_cast<std::size_t>(r * nc + r)] = std::sqrt(std::max(sum, 1e-300));
      else m_coarseL[static_cast<std::size_t>(r * nc + q)] = sum / m_coarseL[static_cast<std::size_t>(q * nc + q)];
    }
  m_coarseLt.assign(m_coarseL.size(), 0.0);
  for (int r = 0; r < nc; ++r)
    for (int q = 0; q <= r; ++q) m_coarseLt[static_cast<std::size_t>(q * nc + r)] = m_coarseL[static_cast<std::size_t>(r * nc + q)];
  m_coarseR.assign(static_cast<std::size_t>(nc) + 1, 0.0);
  m_coarseX.assign(static_cast<std::size_t>(nc) + 1, 0.0);
}

TAKO_FLUID_SIMD
void PressureSolver::computeDivergence(const MacVelocity& g, std::vector<double>& out) const {
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  const double* u = g.u.data();
  const double* v = g.v.data();
  const double* w = g.w.data();
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const double* ur = u + g.uIndex(0, j, k);
      const double* vr = v + g.vIndex(0, j, k);
      const double* vr1 = v + g.vIndex(0, j + 1, k);
      const double* wr = w + g.wIndex(0, j, k);
      const double* wr1 = w + g.wIndex(0, j, k + 1);
      const std::size_t c0 = padded(0, j, k);
      double* o = out.data() + c0;
      const double* f = m_fluid.data() + c0;
      for (int i = 0; i < m_nx; ++i)
        o[i] = f[i] * ((ur[i + 1] - ur[i]) * ihx + (vr1[i] - vr[i]) * ihy + (wr1[i] - wr[i]) * ihz);
    }
}

TAKO_FLUID_SIMD
void PressureSolver::applyA(const std::vector<double>& s, std::vector<double>& out) const {
  const double* sp = s.data();
  // Signed strides: `i - m_sy` in size_t would wrap to a huge offset (undefined pointer
  // arithmetic, found by clang's UBSan), even though the cell it names is in range.
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const std::size_t c0 = padded(0, j, k);
      const double* d = m_diag.data() + c0;
      const double* ox = m_offX.data() + c0;
      const double* oy = m_offY.data() + c0;
      const double* oz = m_offZ.data() + c0;
      const double* oyb = m_offY.data() + c0 - m_sy;
      const double* ozb = m_offZ.data() + c0 - m_sz;
      const double* sc = sp + c0;
      double* o = out.data() + c0;
      for (int i = 0; i < m_nx; ++i)
        o[i] = d[i] * sc[i] - ox[i] * sc[i + 1] - ox[i - 1] * sc[i - 1] - oy[i] * sc[i + sy] - oyb[i] * sc[i - sy] -
               oz[i] * sc[i + sz] - ozb[i] * sc[i - sz];
    }
}

TAKO_FLUID_SIMD
void PressureSolver::applyPreconditioner(const std::vector<double>& r, std::vector<double>& z) {
  // Why: MIC(0) is L Lᵀ with L's off-diagonals A's lower couplings × prec; solve
  // L q = r forward, then Lᵀ z = q backward (Bridson 2015, Fig. 5.8). Each row is
  // split in two: the terms from the rows below/behind (independent along the row,
  // so they vectorise), then the short recurrence along x.
  double* q = m_q.data();
  double* zp = z.data();
  const double* prec = m_prec.data();
  const double* my = m_my.data();
  const double* mz = m_mz.data();
  const double* fx = m_chainForward.data();
  const double* bx = m_chainBackward.data();
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  const int nx = m_nx;
  // Why: the x-recurrence of one row is a chain of dependent multiply-adds (its latency,
  // not the arithmetic, set the cost). Rows on one anti-diagonal j + k = d depend only on
  // rows of diagonal d − 1, so their chains are interleaved to run side by side. Every
  // element gets the same operations in the same order as a row-by-row sweep.
  const std::size_t* rows = m_wavefrontRows.data();
  const std::size_t diagonals = m_wavefrontStart.size() - 1;
  for (std::size_t d = 0; d < diagonals; ++d) {
    const std::size_t first = m_wavefrontStart[d], last = m_wavefrontStart[d + 1];
    for (std::size_t row = first; row < last; ++row) {
      const std::size_t c0 = rows[row];
      double* qr = q + c0;
      const double* rr = r.data() + c0;
      const double* pr = prec + c0;
      const double* myb = my + c0 - m_sy;
      const double* mzb = mz + c0 - m_sz;
      const double* qyb = q + c0 - m_sy;
      const double* qzb = q + c0 - m_sz;
      for (int i = 0; i < nx; ++i) qr[i] = (rr[i] + myb[i] * qyb[i] + mzb[i] * qzb[i]) * pr[i];
    }
    for (int i = 0; i < nx; ++i)
      for (std::size_t row = first; row < last; ++row) {
        const std::size_t c = rows[row] + static_cast<std::size_t>(i);
        q[c] += fx[c] * q[c - 1];
      }
  }
  for (std::size_t d = diagonals; d-- > 0;) {
    const std::size_t first = m_wavefrontStart[d], last = m_wavefrontStart[d + 1];
    for (std::size_t row = first; row < last; ++row) {
      const std::size_t c0 = rows[row];
      double* zr = zp + c0;
      const double* qr = q + c0;
      const double* pr = prec + c0;
      const double* myr = my + c0;
      const double* mzr = mz + c0;
      for (int i = 0; i < nx; ++i) zr[i] = (qr[i] + myr[i] * zr[i + sy] + mzr[i] * zr[i + sz]) * pr[i];
    }
    for (int i = nx - 1; i >= 0; --i)
      for (std::size_t row = first; row < last; ++row) {
        const std::size_t c = rows[row] + static_cast<std::size_t>(i);
        zp[c] += bx[c] * zp[c + 1];
      }
  }
  // Coarse correction: z += P Ac⁻¹ Pᵀ r.
  const int nc = m_cx * m_cy * m_cz;
  // Why: aggregates are runs of m_bx cells along x, so each run is summed in a
  // register (a scatter-add per cell would serialise on the shared coarse slot).
  std::fill(m_coarseR.begin(), m_coarseR.end(), 0.0);
  double* cr = m_coarseR.data();
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const double* rr = r.data() + padded(0, j, k);
      const int rowBase = m_cx * (j / m_by + m_cy * (k / m_bz));
      for (int i0 = 0, a = rowBase; i0 < m_nx; i0 += m_bx, ++a) {
        const int i1 = std::min(i0 + m_bx, m_nx);
        double sum = 0.0;
        for (int i = i0; i < i1; ++i) sum += rr[i];
        cr[a] += sum;
      }
    }
  for (int a = 0; a < nc; ++a) {
    double sum = m_coarseR[static_cast<std::size_t>(a)];
    const double* row = m_coarseL.data() + static_cast<std::size_t>(a) * static_cast<std::size_t>(nc);
    sum -= dotRange(row, m_coarseX.data(), 0, a);
    m_coarseX[static_cast<std::size_t>(a)] = sum / row[a];
  }
  for (int a = nc - 1; a >= 0; --a) {
    double sum = m_coarseX[static_cast<std::size_t>(a)];
    const double* row = m_coarseLt.data() + static_cast<std::size_t>(a) * static_cast<std::size_t>(nc);
    sum -= dotRange(row, m_coarseX.data(), a + 1, nc);
    m_coarseX[static_cast<std::size_t>(a)] = sum / m_coarseL[static_cast<std::size_t>(a * nc + a)];
  }
  const double* cx = m_coarseX.data();
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const std::size_t c0 = padded(0, j, k);
      double* zr = zp + c0;
      const double* fl = m_fluid.data() + c0;
      const int rowBase = m_cx * (j / m_by + m_cy * (k / m_bz));
      for (int i0 = 0, a = rowBase; i0 < m_nx; i0 += m_bx, ++a) {
        const int i1 = std::min(i0 + m_bx, m_nx);
        const double x = cx[a];
        for (int i = i0; i < i1; ++i) zr[i] += x * fl[i];
      }
    }
}

TAKO_FLUID_SIMD
double PressureSolver::dot(const std::vector<double>& a, const std::vector<double>& b) const {
  // Why: a fixed summation order (ghosts included, they are zero) keeps results bit-identical.
  // Four interleaved partial sums break the add latency chain; n is a multiple of 4 or the tail is added last.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  const std::size_t n = a.size(), n4 = n - n % 4;
  const double* pa = a.data();
  const double* pb = b.data();
  for (std::size_t c = 0; c < n4; c += 4) {
    s0 += pa[c] * pb[c];
    s1 += pa[c + 1] * pb[c + 1];
    s2 += pa[c + 2] * pb[c + 2];
    s3 += pa[c + 3] * pb[c + 3];
  }
  for (std::size_t c = n4; c < n; ++c) s0 += pa[c] * pb[c];
  return (s0 + s1) + (s2 + s3);
}

TAKO_FLUID_SIMD
void PressureSolver::addInflowResponse(const Vec3& inflowChange, double sign) {
  for (std::size_t c = 0; c < 3; ++c) {
    const double a = sign * inflowChange[static_cast<Eigen::Index>(c)];
    if (a == 0.0 || m_basisPhi[c].size() != m_phi.size()) continue;
    const double* b = m_basisPhi[c].data();
    double* phi = m_phi.data();
    for (std::size_t q = 0; q < m_phi.size(); ++q) phi[q] += a * b[q];
  }
}

SolverStats PressureSolver::project(MacVelocity& vel, double tolerance, int maxIterations) {
  return project(vel, tolerance, maxIterations, Vec3::Zero());
}

void PressureSolver::setInflowBasis(const std::array<MacVelocity, 3>& basis) {
  for (std::size_t c = 0; c < 3; ++c) {
    computeDivergence(basis[c], m_rhs);
    for (auto& x : m_rhs) x = -x;
    std::vector<double>& phi = m_basisPhi[c];
    phi.assign(m_rhs.size(), 0.0);
    std::swap(phi, m_phi);
    const double bNorm2 = dot(m_rhs, m_rhs);
    m_r = m_rhs;
    double rNorm2 = bNorm2;
    // Why: the basis is reused every step, so it is solved far tighter than a step.
    if (bNorm2 > 0.0) solve(1e-20 * bNorm2, 100000, rNorm2);
    std::swap(phi, m_phi);
  }
}

TAKO_FLUID_SIMD
int PressureSolver::solve(double target2, int maxIterations, double& rNorm2) {
  // Preconditioned conjugate gradients (Bridson 2015, Fig. 4.1) from m_phi with
  // residual m_r; stops when |r|² ≤ target2.
  int iterations = 0;
  if (rNorm2 <= target2) return 0;
  applyPreconditioner(m_r, m_z);
  m_s = m_z;
  double sigma = dot(m_z, m_r);
  const std::size_t n = m_r.size();
  for (int it = 0; it < maxIterations; ++it) {
    applyA(m_s, m_t);
    const double st = dot(m_s, m_t);
    if (st <= 0.0) break;
    const double alpha = sigma / st;
    double* phi = m_phi.data();
    double* r = m_r.data();
    const double* s = m_s.data();
    const double* t = m_t.data();
    for (std::size_t c = 0; c < n; ++c) {
      phi[c] += alpha * s[c];
      r[c] -= alpha * t[c];
    }
    rNorm2 = dot(m_r, m_r);
    iterations = it + 1;
    if (rNorm2 <= target2) break;
    applyPreconditioner(m_r, m_z);
    const double sigmaNew = dot(m_z, m_r);
    const double beta = sigmaNew / sigma;
    sigma = sigmaNew;
    double* sp = m_s.data();
    const double* z = m_z.data();
    for (std::size_t c = 0; c < n; ++c) sp[c] = z[c] + beta * sp[c];
  }
  return iterations;
}

TAKO_FLUID_SIMD
SolverStats PressureSolver::project(MacVelocity& vel, double tolerance, int maxIterations, const Vec3& inflowChange) {
  SolverStats stats;
  // A φ = −∇·u*: afterwards ∇·(u* − ∇φ) = −(b − A φ), so the CG residual IS the divergence left.
  computeDivergence(vel, m_rhs);
  for (auto& x : m_rhs) x = -x;
  const double bNorm2 = dot(m_rhs, m_rhs);
  const double count = static_cast<double>(std::max<std::size_t>(m_fluidCount, 1));
  stats.residualBeforeRms = std::sqrt(bNorm2 / count);
  if (bNorm2 == 0.0) return stats;
  const double target2 = tolerance * tolerance * bNorm2;

  // Warm start: the pressure that balanced advection last step (kept without its
  // inflow part: that answered last step's inflow change, which is not repeated)
  // plus the exact response to this step's inflow change.
  addInflowResponse(inflowChange, 1.0);
  applyA(m_phi, m_t);
  for (std::size_t c = 0; c < m_r.size(); ++c) m_r[c] = m_rhs[c] - m_t[c];
  double rNorm2 = dot(m_r, m_r);
  stats.residualWarmStartRms = std::sqrt(rNorm2 / count);
  stats.iterations = solve(target2, maxIterations, rNorm2);
  stats.residualAfterRms = std::sqrt(rNorm2 / count);

  // u ← u − ∇φ on the faces where the gradient acts (ghost φ = 0 is the outflow's ambient pressure).
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  const double* phi = m_phi.data();
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const std::size_t c0 = padded(0, j, k);
      double* u = vel.u.data() + vel.uIndex(0, j, k);
      const double* gm = m_uGrad.data() + vel.uIndex(0, j, k);
      for (int i = 0; i <= m_nx; ++i) u[i] -= gm[i] * (phi[c0 + static_cast<std::size_t>(i)] - phi[c0 + static_cast<std::size_t>(i) - 1]) * ihx;
    }
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j <= m_ny; ++j) {
      const std::size_t c0 = padded(0, j, k);
      double* v = vel.v.data() + vel.vIndex(0, j, k);
      const double* gm = m_vGrad.data() + vel.vIndex(0, j, k);
      for (int i = 0; i < m_nx; ++i) v[i] -= gm[i] * (phi[c0 + static_cast<std::size_t>(i)] - phi[c0 + static_cast<std::size_t>(i) - m_sy]) * ihy;
    }
  for (int k = 0; k <= m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const std::size_t c0 = padded(0, j, k);
      double* w = vel.w.data() + vel.wIndex(0, j, k);
      const double* gm = m_wGrad.data() + vel.wIndex(0, j, k);
      for (int i = 0; i < m_nx; ++i) w[i] -= gm[i] * (phi[c0 + static_cast<std::size_t>(i)] - phi[c0 + static_cast<std::size_t>(i) - m_sz]) * ihz;
    }
  addInflowResponse(inflowChange, -1.0);
  return stats;
}

double PressureSolver::divergenceRms(const MacVelocity& vel) const {
  std::vector<double> div(m_rhs.size(), 0.0);
  computeDivergence(vel, div);
  double sum = 0.0;
  for (double d : div) sum += d * d;
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(m_fluidCount, 1)));
}

void PressureSolver::hashInto(StateHash& h) const {
  for (double p : m_phi) h.add(p);
}

}  // namespace tako::fluid
