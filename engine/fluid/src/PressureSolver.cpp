#include "PressureSolver.h"

#include "Simd.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace tako::fluid {

namespace {
// Why: the 7-point product out = A s over one linear run of the padded grid, from the
// first interior cell to the last, ghost cells between rows and planes included: a
// ghost has zero coefficients, and so have the couplings reaching it from its interior
// neighbours, so its result is 0 (ghosts stay 0) and every interior cell gets exactly
// the row-by-row expression. One long loop instead of n² rows of n cells. Signed strides:
// `c - sy` in size_t would wrap (undefined pointer arithmetic, found by clang's UBSan).
template <typename T>
TAKO_FLUID_SIMD void stencil7Run(const T* __restrict d, const T* __restrict ox, const T* __restrict oy, const T* __restrict oz,
                                 const T* __restrict s, T* __restrict out, std::ptrdiff_t first, std::ptrdiff_t last,
                                 std::ptrdiff_t sy, std::ptrdiff_t sz) {
  for (std::ptrdiff_t c = first; c <= last; ++c)
    out[c] = d[c] * s[c] - ox[c] * s[c + 1] - ox[c - 1] * s[c - 1] - oy[c] * s[c + sy] - oy[c - sy] * s[c - sy] -
             oz[c] * s[c + sz] - oz[c - sz] * s[c - sz];
}

// Small fixed-width vectors (GCC/Clang vector extensions): four floats, four doubles.
// Without AVX each operation becomes two SSE2 ones, with the same rounding per lane.
using Float4 = float __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));
inline Float4 load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(float* p, Float4 v) { std::memcpy(p, &v, sizeof v); }
// Eight floats at any float address, read and written in place (the type may alias
// float and needs only float alignment). Vectors of 32 bytes never cross a function
// boundary by value: without AVX that would change the ABI.
using Float8 = float __attribute__((vector_size(32), aligned(4), may_alias));
inline Float8& at8(float* p) { return *reinterpret_cast<Float8*>(p); }
inline const Float8& at8(const float* p) { return *reinterpret_cast<const Float8*>(p); }
// Four doubles at any double address, read in place (as Float8 for floats).
using Double4Ref = double __attribute__((vector_size(32), aligned(8), may_alias));
inline const Double4Ref& at4d(const double* p) { return *reinterpret_cast<const Double4Ref*>(p); }
// Eight floats as a value (register).
using Vec8 = float __attribute__((vector_size(32)));
// Four floats as a value and in place, and the shuffles that shift a block by one to
// three lanes, taking the missing lanes from the block before (Back) or after (Ahead).
using Vec4 = float __attribute__((vector_size(16)));
using Float4Ref = float __attribute__((vector_size(16), aligned(4), may_alias));
inline Float4Ref& at4(float* p) { return *reinterpret_cast<Float4Ref*>(p); }
inline const Float4Ref& at4(const float* p) { return *reinterpret_cast<const Float4Ref*>(p); }
// (__builtin_shufflevector, which GCC ≥ 12 and clang both have: clang, which builds the
// fuzzers, has no __builtin_shuffle. Macros, because the lanes must be constants.)
#define TAKO_BACK1(before, block) __builtin_shufflevector((before), (block), 3, 4, 5, 6)
#define TAKO_BACK2(before, block) __builtin_shufflevector((before), (block), 2, 3, 4, 5)
#define TAKO_BACK3(before, block) __builtin_shufflevector((before), (block), 1, 2, 3, 4)
#define TAKO_AHEAD1(block, after) __builtin_shufflevector((block), (after), 1, 2, 3, 4)
#define TAKO_AHEAD2(block, after) __builtin_shufflevector((block), (after), 2, 3, 4, 5)
#define TAKO_AHEAD3(block, after) __builtin_shufflevector((block), (after), 3, 4, 5, 6)
// x where m > 0, else 0 (fluid6c: a mask from a coefficient already loaded, instead of
// loading the fluid mask): eight lanes, bitwise.
using Int8v = int __attribute__((vector_size(32)));
#define TAKO_KEEP_WHERE(x, m) __builtin_bit_cast(Vec8, __builtin_bit_cast(Int8v, Vec8(x)) & (Vec8(m) > Vec8{}))
#define TAKO_SUM_LANES8(v) ((((v)[0] + (v)[1]) + ((v)[2] + (v)[3])) + (((v)[4] + (v)[5]) + ((v)[6] + (v)[7])))
#define TAKO_WIDEN(v) __builtin_convertvector((v), Double4)
#define TAKO_SUM_LANES(v) (((v)[0] + (v)[1]) + ((v)[2] + (v)[3]))

// fluid6a: one row of MIC(0)'s sweeps on whole four-cell blocks (see
// preconditionForward): the factor's diagonal prec, and the couplings either loaded
// (general rows) or the axes' constants.
struct MicRow {
  const float* prec;
  const float* ox;
  const float* oy;
  const float* oz;
  Vec4 kx, ky, kz;
  std::ptrdiff_t sy, sz, blocks;
};

// Forward: v = (r + c_y·y₋y + c_z·y₋z)·prec, q = v + fx·(v₋₁ + fx₋₁·(v₋₂ + fx₋₂·v₋₃)) with
// fx = (c_x₋₁·prec₋₁)·prec, stored as y = prec·q; r added to the row's coarse accumulator.
// (General is a constant at every call; inlined, each call gets its own loop. A plain
// parameter, not a template one: GCC 12 warns wrongly about the shuffled vectors in a template.)
// (fluid6c: and |q|² into qq, see preconditionForward.)
inline __attribute__((always_inline)) void micForwardRow(const MicRow& m, bool general, const float* r, float* q,
                                                         std::ptrdiff_t c0, float* acc, Vec4& qq) {
  Vec4 prev{}, pPrev{}, fPrev{}, oxPrev{};
  for (std::ptrdiff_t b = 0, c = c0; b < m.blocks; ++b, c += 4) {
    const Vec4 rb = at4(r + c);
    at4(acc + 4 * b) += rb;
    const Vec4 p0 = at4(m.prec + c);
    Vec4 cx = m.kx, cy = m.ky, cz = m.kz;
    if (general) {
      const Vec4 ox0 = at4(m.ox + c);
      cx = TAKO_BACK1(oxPrev, ox0);
      oxPrev = ox0;
      cy = at4(m.oy + c - m.sy);
      cz = at4(m.oz + c - m.sz);
    }
    const Vec4 vb = ((rb + cy * Vec4(at4(q + c - m.sy))) + cz * Vec4(at4(q + c - m.sz))) * p0;
    const Vec4 v1 = TAKO_BACK1(prev, vb);
    const Vec4 v2 = TAKO_BACK2(prev, vb);
    const Vec4 v3 = TAKO_BACK3(prev, vb);
    // fx one and two cells back, shuffled from this block's and the last one's (0
    // before the row: the row's ghost cells have prec = 0).
    const Vec4 f0 = (cx * TAKO_BACK1(pPrev, p0)) * p0;
    const Vec4 f1 = TAKO_BACK1(fPrev, f0);
    const Vec4 f2 = TAKO_BACK2(fPrev, f0);
    const Vec4 qb = vb + f0 * (v1 + f1 * (v2 + f2 * v3));
    at4(q + c) = p0 * qb;
    qq += qb * qb;
    prev = vb;
    pPrev = p0;
    fPrev = f0;
  }
}

// Backward: v = y + prec²·(c_y·z₊y + c_z·z₊z), z = v + bx·(v₊₁ + bx₊₁·(v₊₂ +
// bx₊₂·v₊₃)) with bx = (c_x·prec)·prec. y is read from the forward sweep's row (yRow),
// z written to zRow, whose next row is zRow + sy, and z₊z read from zUp (fluid6c: z
// goes to a ring of planes, see preconditionedDirection).
inline __attribute__((always_inline)) void micBackwardRow(const MicRow& m, bool general, std::ptrdiff_t c0,
                                                          const float* yRow, float* zRow, const float* zUp) {
  Vec4 next{}, gNext{};
  for (std::ptrdiff_t b = m.blocks - 1, o = 4 * (m.blocks - 1); b >= 0; --b, o -= 4) {
    const std::ptrdiff_t c = c0 + o;
    const Vec4 p0 = at4(m.prec + c);
    Vec4 cx = m.kx, cy = m.ky, cz = m.kz;
    if (general) {
      cx = at4(m.ox + c);
      cy = at4(m.oy + c);
      cz = at4(m.oz + c);
    }
    const Vec4 vb = Vec4(at4(yRow + o)) + (p0 * p0) * (cy * Vec4(at4(zRow + o + m.sy)) + cz * Vec4(at4(zUp + o)));
    const Vec4 v1 = TAKO_AHEAD1(vb, next);
    const Vec4 v2 = TAKO_AHEAD2(vb, next);
    const Vec4 v3 = TAKO_AHEAD3(vb, next);
    const Vec4 g0 = (cx * p0) * p0;
    const Vec4 g1 = TAKO_AHEAD1(g0, gNext);
    const Vec4 g2 = TAKO_AHEAD2(g0, gNext);
    at4(zRow + o) = vb + g0 * (v1 + g1 * (v2 + g2 * v3));
    next = vb;
    gNext = g0;
  }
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
  // The warm start keeps the response to the last inflow change (see project()); it
  // belongs to the old basis, so it is taken out before the operator changes.
  addInflowResponse(-m_pendingInflow);
  m_pendingInflow = Vec3::Zero();
  m_tValid = false;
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
  std::vector<double> prec(n, 0.0);
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j)
      for (int i = 0; i < m_nx; ++i) {
        const std::size_t c = padded(i, j, k);
        if (m_fluid[c] == 0.0) continue;
        const std::size_t a = c - 1, b = c - m_sy, d = c - m_sz;
        const double pa = prec[a], pb = prec[b], pd = prec[d];
        double e = m_diag[c] - (m_offX[a] * pa) * (m_offX[a] * pa) - (m_offY[b] * pb) * (m_offY[b] * pb) -
                   (m_offZ[d] * pd) * (m_offZ[d] * pd) -
                   kMicTau * (m_offX[a] * (m_offY[a] + m_offZ[a]) * pa * pa + m_offY[b] * (m_offX[b] + m_offZ[b]) * pb * pb +
                              m_offZ[d] * (m_offX[d] + m_offY[d]) * pd * pd);
        if (e < kMicSigma * m_diag[c]) e = m_diag[c];
        prec[c] = 1.0 / std::sqrt(e);
      }
  // Why: the inner CG works in single precision (see solve()), so the operator and the
  // factor it uses are stored as floats: half the memory, twice the values per vector.
  const auto toFloat = [n](const auto& f, std::vector<float>& out) {
    out.resize(n);
    for (std::size_t c = 0; c < n; ++c) out[c] = static_cast<float>(f(c));
  };
  toFloat([&](std::size_t c) { return m_diag[c]; }, m_fDiag);
  toFloat([&](std::size_t c) { return m_offX[c]; }, m_fOffX);
  toFloat([&](std::size_t c) { return m_offY[c]; }, m_fOffY);
  toFloat([&](std::size_t c) { return m_offZ[c]; }, m_fOffZ);
  toFloat([&](std::size_t c) { return prec[c]; }, m_prec);
  // (The factor's off-diagonal terms follow from prec and the couplings, see
  // preconditionForward: forward fx[c] = offX[c−1]·prec[c−1]·prec[c], backward bx[c] =
  // offX[c]·prec[c]², the transposed system scaled by prec; my = offY·prec, mz = offZ·prec.)
  m_rowScratch.assign(static_cast<std::size_t>(m_nx + 6), 0.0f);
  m_chainScratch.assign(static_cast<std::size_t>(m_nx + 6), 0.0f);
  // Why: the couplings between two unknowns are 1/h² along their axis except across a
  // prescribed face between two of them (at the edges of the inflow planes, where a
  // plane cell touches an outflow side and so is an unknown). The inner CG's 7-point
  // product uses the three constants instead of loading six coupling arrays, except in
  // the 8-cell blocks of its run (see applyAf) that hold a cell with another coupling.
  {
    const std::size_t first = padded(0, 0, 0), last = padded(m_nx - 1, m_ny - 1, m_nz - 1);
    m_generalBlock.assign((last + 1 - first) / 8 + 1, 0);
    m_generalRow.assign(static_cast<std::size_t>(m_ny * m_nz), 0);
    const auto differs = [&](std::size_t c, std::size_t d, double off, double k) {
      return m_fluid[c] != 0.0 && m_fluid[d] != 0.0 && off != k;
    };
    for (std::size_t c = first; c <= last; ++c) {
      const bool general = differs(c, c + 1, m_offX[c], ix2) || differs(c, c - 1, m_offX[c - 1], ix2) ||
                           differs(c, c + m_sy, m_offY[c], iy2) || differs(c, c - m_sy, m_offY[c - m_sy], iy2) ||
                           differs(c, c + m_sz, m_offZ[c], iz2) || differs(c, c - m_sz, m_offZ[c - m_sz], iz2);
      if (general) m_generalBlock[(c - first) / 8] = 1;
      // (row of cell c: its j + ny·k; only fluid cells can be general)
      if (general) {
        const std::size_t jk = c / m_sy;  // (j + 1) + py·(k + 1)
        const std::size_t j = jk % static_cast<std::size_t>(m_py) - 1, k = jk / static_cast<std::size_t>(m_py) - 1;
        m_generalRow[j + static_cast<std::size_t>(m_ny) * k] = 1;
      }
    }
  }
  m_fCouplings = {static_cast<float>(ix2), static_cast<float>(iy2), static_cast<float>(iz2)};
  m_t.assign(n, 0.0);
  for (auto* v : {&m_rhs, &m_rhsNext, &m_r}) v->assign(n, 0.0f);
  for (auto* v : {&m_fr, &m_fz, &m_fs, &m_ft, &m_fe}) v->assign(n, 0.0f);
  m_zRing.assign(3 * m_sz, 0.0f);
  clearHistory();
  buildCoarse();
  // Why: keep the warm start across re-configuration only when the grid is unchanged.
  if (m_phi.size() != n) m_phi.assign(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) m_phi[c] *= m_fluid[c];
  const auto toF = [](const std::vector<double>& a, std::vector<float>& b) {
    b.resize(a.size());
    for (std::size_t q = 0; q < a.size(); ++q) b[q] = static_cast<float>(a[q]);
  };
  toF(m_uGrad, m_uGradF);
  toF(m_vGrad, m_vGradF);
  toF(m_wGrad, m_wGradF);
  toF(m_fluid, m_fluidF);
}

void PressureSolver::buildCoarse() {
  // Why: MIC(0) removes the high-frequency error fast but the smoothest modes (a
  // pressure that varies across the whole domain, as an inflow change needs) slowly;
  // a coarse space of piecewise-constant aggregates handles exactly those (an
  // additive two-level Schwarz preconditioner; Toselli & Widlund 2005, ch. 2).
  // Aggregates per axis: nc ≈ √(1.4·N) (sized when the coarse solve was a dense
  // inverse, nc² operations, near a tenth of a fine iteration), and (fluid7cg, with the
  // banded factor, nc·cx·cy operations) at least one per 8 cells, capped at 16 per axis
  // (a band of 256, 4 MB at 128³). 16³ → 4³, 32³ → 6³, 64³ → 8³, 128³ → 16³. At 128³
  // flat-field 16³ aggregates need 5.9 CG iterations a step instead of 7.0 with 10³
  // (tako-bench-fluid, 152 against 159 ms a step); at 64³ 4 × 8 × 8, 8 × 8 × 4,
  // 4 × 8 × 4 and 8 × 4 × 8 cells cost the same as 8³ within the noise (fewer
  // iterations, 3.46–3.56 against 3.73 on flat-field, 4.52–4.65 against 4.97 on the
  // hill, paid by the larger coarse solve).
  const double cells = static_cast<double>(m_nx) * m_ny * m_nz;
  const int largest = std::max({m_nx, m_ny, m_nz});
  const int perAxis = std::clamp(std::max(static_cast<int>(std::lround(std::cbrt(std::sqrt(1.4 * cells)))), (largest + 7) / 8), 1, 16);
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
  // Ac = Pᵀ A P, assembled from the 7-point stencil directly. Aggregates are numbered x
  // fastest, then y, then z, so Ac couples a to a ± 1, a ± cx and a ± cx·cy only: a band
  // of half-width cx·cy (rounded up to whole 8-lane blocks: W), stored row by row as
  // band[a·W + m] = Ac(a, a − W + m) for m < W, and its diagonal apart.
  const int w = std::max(8, (m_cx * m_cy + 7) / 8 * 8);
  m_coarseW = w;
  const std::size_t ws = static_cast<std::size_t>(w);
  const std::size_t ncs = static_cast<std::size_t>(nc);
  std::vector<double> band(ncs * ws, 0.0), diag(ncs, 0.0);
  const auto addEntry = [&](int a, int b, double value) {
    if (a >= nc || b >= nc) return;
    if (a == b) diag[static_cast<std::size_t>(a)] += value;
    else if (b < a) band[static_cast<std::size_t>(a) * ws + static_cast<std::size_t>(b - a + w)] += value;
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
  for (std::size_t a = 0; a < ncs; ++a)
    if (diag[a] == 0.0) diag[a] = 1.0;
  // Why (fluid7cg): Ac⁻¹ was a dense inverse, nc² floats read every CG iteration (1 MB
  // at 64³'s 512 aggregates, out of the caches by the time it is read again, and the
  // reason more aggregates did not pay). A banded Cholesky factor Ac = L Lᵀ (the band
  // fills in, nothing outside it) is nc·W floats (128 KB at 512 aggregates), built in
  // O(nc·W²) instead of O(nc³), and solved by one forward and one backward
  // substitution. Built in double, stored in single precision like the rest of the
  // preconditioner (the coarse level is then exactly (L̃ L̃ᵀ)⁻¹ of the rounded factor,
  // symmetric positive definite whatever the rounding). The coarse matrix is SPD:
  // every aggregate reaches an outflow.
  std::vector<double> lb(ncs * ws, 0.0), ld(ncs, 0.0);
  for (int r = 0; r < nc; ++r) {
    const std::size_t rs = static_cast<std::size_t>(r);
    for (int t = std::max(0, r - w); t < r; ++t) {
      const std::size_t ts = static_cast<std::size_t>(t);
      double sum = band[rs * ws + static_cast<std::size_t>(t - r + w)];
      for (int u = std::max(0, r - w); u < t; ++u)
        sum -= lb[rs * ws + static_cast<std::size_t>(u - r + w)] * lb[ts * ws + static_cast<std::size_t>(u - t + w)];
      lb[rs * ws + static_cast<std::size_t>(t - r + w)] = sum / ld[ts];
    }
    double sum = diag[rs];
    for (int u = std::max(0, r - w); u < r; ++u) {
      const double l = lb[rs * ws + static_cast<std::size_t>(u - r + w)];
      sum -= l * l;
    }
    ld[rs] = std::sqrt(std::max(sum, 1e-300));
  }
  m_coarseBand.assign(lb.size(), 0.0f);
  for (std::size_t q = 0; q < lb.size(); ++q) m_coarseBand[q] = static_cast<float>(lb[q]);
  m_coarseInvDiag.assign(ncs, 0.0f);
  for (std::size_t a = 0; a < ncs; ++a) m_coarseInvDiag[a] = static_cast<float>(1.0 / ld[a]);
  // (W zeros before the coarse unknowns: the band's entries before row 0 are 0 and read them)
  m_coarseY.assign(ws + ncs, 0.0f);
  m_coarseR.assign(static_cast<std::size_t>(nc), 0.0f);
  m_coarseX.assign(static_cast<std::size_t>(nc), 0.0f);
  m_coarseRows.assign(static_cast<std::size_t>(m_nx) * static_cast<std::size_t>(m_cy * m_cz), 0.0f);
  m_blockRowOfJ.resize(static_cast<std::size_t>(m_ny));
  for (int j = 0; j < m_ny; ++j) m_blockRowOfJ[static_cast<std::size_t>(j)] = j / m_by;
  m_blockRowOfK.resize(static_cast<std::size_t>(m_nz));
  for (int k = 0; k < m_nz; ++k) m_blockRowOfK[static_cast<std::size_t>(k)] = m_cy * (k / m_bz);
}

TAKO_FLUID_SIMD
void PressureSolver::computeDivergence(const MacVelocity& g, std::vector<double>& out) const {
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  const float* u = g.u.data();
  const float* v = g.v.data();
  const float* w = g.w.data();
  const auto d = [](float x) { return static_cast<double>(x); };
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const float* ur = u + g.uIndex(0, j, k);
      const float* vr = v + g.vIndex(0, j, k);
      const float* vr1 = v + g.vIndex(0, j + 1, k);
      const float* wr = w + g.wIndex(0, j, k);
      const float* wr1 = w + g.wIndex(0, j, k + 1);
      const std::size_t c0 = padded(0, j, k);
      double* o = out.data() + c0;
      const double* f = m_fluid.data() + c0;
      for (int i = 0; i < m_nx; ++i)
        o[i] = f[i] * ((d(ur[i + 1]) - d(ur[i])) * ihx + (d(vr1[i]) - d(vr[i])) * ihy + (d(wr1[i]) - d(wr[i])) * ihz);
    }
}

template <typename T>
void PressureSolver::stencil7(const T* d, const T* ox, const T* oy, const T* oz, const T* s, T* out) const {
  const std::ptrdiff_t first = static_cast<std::ptrdiff_t>(padded(0, 0, 0));
  const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(padded(m_nx - 1, m_ny - 1, m_nz - 1));
  stencil7Run(d, ox, oy, oz, s, out, first, last, static_cast<std::ptrdiff_t>(m_sy), static_cast<std::ptrdiff_t>(m_sz));
}

void PressureSolver::applyA(const std::vector<double>& s, std::vector<double>& out) const {
  stencil7(m_diag.data(), m_offX.data(), m_offY.data(), m_offZ.data(), s.data(), out.data());
}

TAKO_FLUID_SIMD
double PressureSolver::preconditionForward(const float* r) {
  // Why: MIC(0) is T Tᵀ with T lower triangular (Bridson 2015, Fig. 5.8: solve T q = r
  // forward, then Tᵀ z = q backward). Row by row, each solve splits in two: the terms
  // from the rows below/behind (independent along the row, so they vectorise), then
  // the row's own bidiagonal system along x, (I − F) q = v with F's subdiagonal
  // fx = offX·prec·prec. Solving that by the recurrence q[c] = v[c] + fx[c]·q[c−1]
  // is a chain of dependent multiply-adds, which cost most of the preconditioner.
  // Instead the inverse is replaced by its Neumann series truncated after F³,
  // (I − F)⁻¹ ≈ I + F + F² + F³: a fixed stencil, vectorised like the first part. The
  // coupling along x is weak next to the diagonal (fx ≈ 0.08 on the default h_y = h_x/2
  // boxes, ≤ 0.25 on cubic cells), so the dropped terms are ≤ fx⁴ of the kept ones
  // (4e-5 and 4e-3). With two terms CG needed more iterations (3.18 instead of 3.15
  // per step at 16³ flat-field, tako-bench-fluid) and the step was slower.
  // The backward solve uses the transposed series, so the preconditioner stays
  // symmetric positive definite, as CG requires (forward G = (B⁻¹ + L_yz)⁻¹ with B the
  // truncated row inverses; backward Gᵀ). The forward result q is stored in z (m_fz); the
  // backward solve (preconditionedDirection, fluid6c) reads it row by row and writes z
  // to a ring of planes.
  // Why (fluid6a): the sweeps read only the factor's diagonal prec and r (and z), not
  // four coefficient arrays each. Every coupling between two unknowns is its axis's
  // 1/h² except in the rows marked general (see configure()), and q and z are 0 where
  // there is no unknown, so the factor's off-diagonal terms follow from prec: my = k_y·prec,
  // mz = k_z·prec, the row chains fx[c] = k_x·prec[c−1]·prec[c] and bx[c] = k_x·prec[c]².
  // The forward sweep stores y = prec·q instead of q: the next rows need q only as
  // my·q = k_y·y, and the backward sweep's (q + my·z₊y + mz·z₊z)·prec is
  // y + prec²·(k_y·z₊y + k_z·z₊z). Per application that is 3 + 4 loads a block instead
  // of 7 + 7, and at 64³ (vectors far larger than the L2) about 24 bytes a cell less.
  // The general rows load the couplings (m_fOff*, which hold the same constants where
  // the coupling is 1/h²): the same expressions either way, so both row paths and both
  // kinds of row give the same result bit for bit.
  float* const q = m_fz.data();
  const float* const prec = m_prec.data();
  const float* const oxA = m_fOffX.data();
  const float* const oyA = m_fOffY.data();
  const float* const ozA = m_fOffZ.data();
  const float kxs = m_fCouplings[0], kys = m_fCouplings[1], kzs = m_fCouplings[2];
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  const int nx = m_nx;
  float* const v = m_rowScratch.data() + 3;    // one row, three zeros on either side
  float* const ch = m_chainScratch.data() + 3;  // the row's chain coefficients, likewise
  const std::uint8_t* const generalRow = m_generalRow.data();
  // Why: the coarse restriction Pᵀ r is gathered during the forward sweep, which reads r
  // anyway (row accumulators, added to in the same row order as a pass of its own would:
  // the same sums bit for bit), and its adds fill the gaps of the sweep's row-to-row
  // dependency chain.
  std::fill(m_coarseRows.begin(), m_coarseRows.end(), 0.0f);
  // Why: the loops store through may-alias vector pointers, after which the compiler
  // must reload every member it reads (it cannot tell the stores do not hit them); the
  // row starts and block rows therefore come from locals.
  const int nyL = m_ny, nzL = m_nz;
  const std::ptrdiff_t firstCell = static_cast<std::ptrdiff_t>(padded(0, 0, 0));
  float* const rowsBase = m_coarseRows.data();
  const int* const rowOfJ = m_blockRowOfJ.data();
  const int* const rowOfK = m_blockRowOfK.data();
  const auto rowStart = [firstCell, sy, sz](int j, int k) { return firstCell + j * sy + k * sz; };
  const auto blockRow = [rowsBase, rowOfJ, rowOfK, nx](int j, int k) {
    return rowsBase + static_cast<std::size_t>(nx) * static_cast<std::size_t>(rowOfJ[j] + rowOfK[k]);
  };
  // Why (fluid6c): z·r without reading r again. The forward sweep is q = G r and the
  // backward z = Gᵀ q (with D = diag(prec), N the row series and K the y/z couplings:
  // G = (N⁻¹ − D K D)⁻¹ D, and the backward series is D Nᵀ D⁻¹), so r·z = |q|² + r_c·x_c,
  // the second term the coarse level's (r vanishes where the prolongation's mask does).
  // Both sums are over values the sweeps hold in registers.
  Vec4 qq4{};
  float qqTail = 0.0f;
  const std::ptrdiff_t blocks = nx / 4;
  const MicRow row{prec, oxA, oyA, ozA, Vec4{kxs, kxs, kxs, kxs}, Vec4{kys, kys, kys, kys}, Vec4{kzs, kzs, kzs, kzs},
                   sy, sz, blocks};
  if (nx % 4 == 0) {
    // Why: rows that are whole multiples of four cells are solved in registers. The
    // row's v never goes through memory: the series needs v shifted by one to three
    // cells, and reading those from a row just stored spans two stores, which the CPU
    // cannot forward, so every row waited for its stores to reach the cache, and rows
    // depend on each other (the next row reads this one's q). The shifted vectors are
    // built by shuffling the block with its neighbour instead. Blocks of four, not
    // eight: a shift across eight lanes needs a shuffle across the two 128-bit halves,
    // which this machine's AMD EPYC (Zen 1, 256-bit operations split in two) executes as
    // eight micro-operations; within four lanes it is one. Same operations in the same
    // order as the general loops below, so the same result bit for bit.
    for (int k = 0; k < nzL; ++k)
      for (int j = 0; j < nyL; ++j) {
        if (generalRow[j + nyL * k] != 0) micForwardRow(row, true, r, q, rowStart(j, k), blockRow(j, k), qq4);
        else micForwardRow(row, false, r, q, rowStart(j, k), blockRow(j, k), qq4);
      }
  } else {
    for (int k = 0; k < nzL; ++k)
      for (int j = 0; j < nyL; ++j) {
        const std::ptrdiff_t c0 = rowStart(j, k);
        const float* rr = r + c0;
        const float* pr = prec + c0;
        const float* oyb = oyA + c0 - sy;
        const float* ozb = ozA + c0 - sz;
        const float* qyb = q + c0 - sy;
        const float* qzb = q + c0 - sz;
        const float* oxb = oxA + c0 - 1;
        float* acc = blockRow(j, k);
        for (int i = 0; i < nx; ++i) acc[i] += rr[i];
        for (int i = 0; i < nx; ++i) v[i] = ((rr[i] + oyb[i] * qyb[i]) + ozb[i] * qzb[i]) * pr[i];
        // fx[c] = (offX[c−1]·prec[c−1])·prec[c] (prec[c−1] = 0 before the row: a ghost).
        for (int i = 0; i < nx; ++i) ch[i] = (oxb[i] * pr[i - 1]) * pr[i];
        float* qr = q + c0;
        // In Horner form: v[c] + fx[c]·(v[c−1] + fx[c−1]·(v[c−2] + fx[c−2]·v[c−3])), stored as prec·q.
        for (int i = 0; i < nx; ++i) {
          const float qi = v[i] + ch[i] * (v[i - 1] + ch[i - 1] * (v[i - 2] + ch[i - 2] * v[i - 3]));
          qr[i] = pr[i] * qi;
          qqTail += qi * qi;
        }
      }
  }
  // Coarse correction: z += P Ac⁻¹ Pᵀ r. Aggregates are blocks of m_bx × m_by × m_bz
  // cells, so the restriction first adds whole rows into one accumulator row per
  // block row (j / m_by, k / m_bz), vectorised along x (in the forward sweep above),
  // then sums each accumulator's runs of m_bx; the prolongation likewise expands each block row's coarse values
  // into one row and adds it, masked to fluid cells, to every row of the block row.
  // (fluid6c: solved between the sweeps, so that the backward sweep can add it to each
  // plane as soon as that plane is final.)
  const int nc = m_cx * m_cy * m_cz;
  const std::size_t rowLen = static_cast<std::size_t>(nx);
  float* cr = m_coarseR.data();
  for (int block = 0; block < m_cy * m_cz; ++block) {
    const float* acc = m_coarseRows.data() + rowLen * static_cast<std::size_t>(block);
    for (int i0 = 0, a = m_cx * block; i0 < nx; i0 += m_bx, ++a) {
      float sum = 0.0f;
      for (int i = i0; i < std::min(i0 + m_bx, nx); ++i) sum += acc[i];
      cr[a] = sum;
    }
  }
  float* cx = m_coarseX.data();
  coarseSolve(cr, cx);
  float rcx = 0.0f;
  for (int a = 0; a < nc; ++a) rcx += cr[a] * cx[a];
  // Each block row's coarse values expanded along x: runs of m_bx equal values.
  for (int block = 0; block < m_cy * m_cz; ++block) {
    float* cRow = m_coarseRows.data() + rowLen * static_cast<std::size_t>(block);
    for (int i0 = 0, a = m_cx * block; i0 < nx; i0 += m_bx, ++a) std::fill(cRow + i0, cRow + std::min(i0 + m_bx, nx), cx[a]);
  }
  return static_cast<double>(TAKO_SUM_LANES(qq4) + qqTail) + static_cast<double>(rcx);
}

TAKO_FLUID_SIMD
void PressureSolver::coarseSolve(const float* g, float* x) {
  // x = Ac⁻¹ r_c by the banded factor (see buildCoarse): forward L y = r_c, a row's
  // band times the W values before it (eight lanes, then the lanes: a fixed order);
  // backward Lᵀ x = y by columns of Lᵀ, which are L's rows (contiguous): x_a is final
  // once the rows after it have been subtracted, then a's row times x_a is subtracted
  // from the W values before it. (The zeros before row 0 stay 0: the band is 0 there.)
  const std::size_t ncs = static_cast<std::size_t>(m_cx * m_cy * m_cz);
  const std::size_t ws = static_cast<std::size_t>(m_coarseW);
  const float* const lb = m_coarseBand.data();
  const float* const invD = m_coarseInvDiag.data();
  float* const y = m_coarseY.data();
  for (std::size_t a = 0; a < ncs; ++a) {
    const float* la = lb + a * ws;
    Vec8 acc{};
    for (std::size_t m = 0; m < ws; m += 8) acc += Vec8(at8(la + m)) * Vec8(at8(y + a + m));
    y[ws + a] = (g[a] - TAKO_SUM_LANES8(acc)) * invD[a];
  }
  for (std::size_t a = ncs; a-- > 0;) {
    const float xa = y[ws + a] * invD[a];
    x[a] = xa;
    const float* la = lb + a * ws;
    for (std::size_t m = 0; m < ws; m += 8) at8(y + a + m) -= Vec8(at8(la + m)) * xa;
  }
}

TAKO_FLUID_SIMD
double PressureSolver::preconditionedDirection(float beta, bool first) {
  // Why (fluid6c): the rest of the preconditioner and CG's new direction and its product
  // in one pass. The backward sweep finishes the planes from the top down, and a
  // plane's MIC(0) values are read only by the plane below it, so z never needs a vector
  // of the grid: it goes to a ring of two planes (and a plane of zeros above the top),
  // and as soon as plane k is swept, plane k + 1 gets its coarse correction and becomes
  // the direction s = z + β s there (β is known: σ = z·r came out of the forward half),
  // and plane k + 2, whose neighbours in s are then final, its product t = A s and s·t.
  // Per CG iteration that is the forward sweep, this pass and the e/r update (fifteen
  // vectors' worth of reads and writes at 64³) instead of the sweeps, the coarse pass, a
  // product, the update and the new direction (twenty-three); the same operations as
  // those passes, so the same CG. The product runs in 8-cell blocks of the padded
  // grid's linear run from its first interior cell (as stencil7Run); a plane's blocks
  // are those up to the one holding its last interior cell, which reach no further than
  // its own ghost cells (two ghost rows lie between planes).
  const float* const yq = m_fz.data();
  float* const sv = m_fs.data();
  float* const tv = m_ft.data();
  const float* const prec = m_prec.data();
  const float* const oxA = m_fOffX.data();
  const float* const oyA = m_fOffY.data();
  const float* const ozA = m_fOffZ.data();
  const float* const d = m_fDiag.data();
  const float kxs = m_fCouplings[0], kys = m_fCouplings[1], kzs = m_fCouplings[2];
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  const int nx = m_nx, nyL = m_ny, nzL = m_nz;
  float* const v = m_rowScratch.data() + 3;    // one row, three zeros on either side
  float* const ch = m_chainScratch.data() + 3;  // the row's chain coefficients, likewise
  const std::uint8_t* const generalRow = m_generalRow.data();
  const std::uint8_t* const generalBlock = m_generalBlock.data();
  const std::ptrdiff_t firstCell = static_cast<std::ptrdiff_t>(padded(0, 0, 0));
  float* const rowsBase = m_coarseRows.data();
  const int* const rowOfJ = m_blockRowOfJ.data();
  const int* const rowOfK = m_blockRowOfK.data();
  float* const ring = m_zRing.data();
  const auto rowStart = [firstCell, sy, sz](int j, int k) { return firstCell + j * sy + k * sz; };
  const auto blockRow = [rowsBase, rowOfJ, rowOfK, nx](int j, int k) {
    return rowsBase + static_cast<std::size_t>(nx) * static_cast<std::size_t>(rowOfJ[j] + rowOfK[k]);
  };
  // Plane k's row j in the ring (plane k's padded slice at ring slot k mod 2; slot 2 stays 0).
  const auto ringRow = [ring, firstCell, sy, sz, nzL](int j, int k) {
    return ring + (k < nzL ? (k & 1) : 2) * sz + (firstCell - sz) + j * sy;
  };
  const MicRow row{prec, oxA, oyA, ozA, Vec4{kxs, kxs, kxs, kxs}, Vec4{kys, kys, kys, kys}, Vec4{kzs, kzs, kzs, kzs},
                   sy, sz, nx / 4};
  const std::ptrdiff_t lastCell = static_cast<std::ptrdiff_t>(padded(nx - 1, nyL - 1, nzL - 1));
  const std::ptrdiff_t fullBlocks = (lastCell + 1 - firstCell) / 8;
  const auto planeBlockEnd = [nx, nyL, sy, sz, fullBlocks](int k) {
    return std::min(fullBlocks, ((nx - 1) + (nyL - 1) * sy + k * sz) / 8 + 1);
  };
  Float8 st8{};
  float stTail = 0.0f;
  for (int k = nzL - 1; k >= -2; --k) {
    if (k >= 0) {
      if (nx % 4 == 0) {
        for (int j = nyL - 1; j >= 0; --j) {
          const std::ptrdiff_t c0 = rowStart(j, k);
          if (generalRow[j + nyL * k] != 0) micBackwardRow(row, true, c0, yq + c0, ringRow(j, k), ringRow(j, k + 1));
          else micBackwardRow(row, false, c0, yq + c0, ringRow(j, k), ringRow(j, k + 1));
        }
      } else {
        // (the forward chains leave ch[] with a row's values; the backward ones need zeros
        // after the row, which the scratch keeps, and write only ch[0..nx))
        for (int j = nyL - 1; j >= 0; --j) {
          const std::ptrdiff_t c0 = rowStart(j, k);
          const float* yr = yq + c0;
          float* zr = ringRow(j, k);
          const float* zu = ringRow(j, k + 1);
          const float* pr = prec + c0;
          const float* oxr = oxA + c0;
          const float* oyr = oyA + c0;
          const float* ozr = ozA + c0;
          for (int i = 0; i < nx; ++i) v[i] = yr[i] + (pr[i] * pr[i]) * (oyr[i] * zr[i + sy] + ozr[i] * zu[i]);
          for (int i = 0; i < nx; ++i) ch[i] = (oxr[i] * pr[i]) * pr[i];
          for (int i = 0; i < nx; ++i) zr[i] = v[i] + ch[i] * (v[i + 1] + ch[i + 1] * (v[i + 2] + ch[i + 2] * v[i + 3]));
        }
      }
    }
    // z = MIC(0)'s part + the coarse correction (masked to the unknowns, where prec > 0),
    // then s = z + β s (s = z on the first iteration: the old s is not read).
    const int kf = k + 1;
    if (kf >= 0 && kf < nzL)
      for (int j = 0; j < nyL; ++j) {
        const std::ptrdiff_t c0 = rowStart(j, kf);
        const float* zr = ringRow(j, kf);
        float* sr = sv + c0;
        const float* pr = prec + c0;
        const float* cRow = blockRow(j, kf);
        int i = 0;
        if (first)
          for (; i + 8 <= nx; i += 8) at8(sr + i) = at8(zr + i) + TAKO_KEEP_WHERE(at8(cRow + i), at8(pr + i));
        else
          for (; i + 8 <= nx; i += 8)
            at8(sr + i) = (at8(zr + i) + TAKO_KEEP_WHERE(at8(cRow + i), at8(pr + i))) + beta * at8(sr + i);
        for (; i < nx; ++i) {
          const float zi = zr[i] + (pr[i] > 0.0f ? cRow[i] : 0.0f);
          sr[i] = first ? zi : zi + beta * sr[i];
        }
      }
    const int ka = k + 2;
    if (ka >= 0 && ka < nzL) {
      // Why: s is 0 wherever there is no unknown (MIC(0)'s factor and the coarse
      // correction are 0 there), so the coupling to such a neighbour does not matter and,
      // in blocks whose cells couple to their unknown neighbours by 1/h² only, every
      // coupling can be its axis's constant; the product is then masked to the unknowns
      // (d > 0 exactly there). Nine loads per block instead of fourteen, the same sums (a
      // product with s = 0 is 0 either way); the other blocks load the couplings.
      std::ptrdiff_t b = ka > 0 ? planeBlockEnd(ka - 1) : 0;
      const std::ptrdiff_t bEnd = planeBlockEnd(ka);
      for (std::ptrdiff_t c = firstCell + 8 * b; b < bEnd; c += 8, ++b) {
        Float8 o;
        if (generalBlock[b] == 0)
          o = TAKO_KEEP_WHERE(at8(d + c) * at8(sv + c) - kxs * at8(sv + c + 1) - kxs * at8(sv + c - 1) -
                                  kys * at8(sv + c + sy) - kys * at8(sv + c - sy) - kzs * at8(sv + c + sz) -
                                  kzs * at8(sv + c - sz),
                              at8(d + c));
        else
          o = at8(d + c) * at8(sv + c) - at8(oxA + c) * at8(sv + c + 1) - at8(oxA + c - 1) * at8(sv + c - 1) -
              at8(oyA + c) * at8(sv + c + sy) - at8(oyA + c - sy) * at8(sv + c - sy) - at8(ozA + c) * at8(sv + c + sz) -
              at8(ozA + c - sz) * at8(sv + c - sz);
        at8(tv + c) = o;
        st8 += at8(sv + c) * o;
      }
      if (ka == nzL - 1)
        for (std::ptrdiff_t c = firstCell + 8 * fullBlocks; c <= lastCell; ++c) {
          tv[c] = d[c] * sv[c] - oxA[c] * sv[c + 1] - oxA[c - 1] * sv[c - 1] - oyA[c] * sv[c + sy] -
                  oyA[c - sy] * sv[c - sy] - ozA[c] * sv[c + sz] - ozA[c - sz] * sv[c - sz];
          stTail += sv[c] * tv[c];
        }
    }
  }
  // (summed as in updateCorrection: eight lanes, then the lanes; a fixed order)
  return static_cast<double>(TAKO_SUM_LANES8(st8) + stTail);
}

TAKO_FLUID_SIMD
double PressureSolver::dot(const std::vector<double>& a, const std::vector<double>& b) const {
  // Why: a fixed summation order (ghosts included, they are zero) keeps results bit-identical.
  // Sixteen interleaved partial sums (four vectors of four lanes) break the add latency
  // chain (four scalar sums left the loop waiting on it); n is a multiple of 16 or the
  // tail is added last.
  Double4 s0{}, s1{}, s2{}, s3{};
  const std::size_t n = a.size(), n16 = n - n % 16;
  const double* pa = a.data();
  const double* pb = b.data();
  for (std::size_t c = 0; c < n16; c += 16) {
    s0 += at4d(pa + c) * at4d(pb + c);
    s1 += at4d(pa + c + 4) * at4d(pb + c + 4);
    s2 += at4d(pa + c + 8) * at4d(pb + c + 8);
    s3 += at4d(pa + c + 12) * at4d(pb + c + 12);
  }
  const Double4 sum4 = (s0 + s1) + (s2 + s3);
  double sum = TAKO_SUM_LANES(sum4);
  for (std::size_t c = n16; c < n; ++c) sum += pa[c] * pb[c];
  return sum;
}

TAKO_FLUID_SIMD
double PressureSolver::updateCorrection(float alpha) {
  // e += α s, r −= α t, and |r|² in one pass. CG's inner products are summed in a
  // fixed order (eight lanes, then the lanes), so the result is the same in every build
  // of the loop, and in single precision like the vectors: a few hundred terms per lane
  // give a relative error near 1e-5, which CG's step lengths tolerate; the residual that
  // decides convergence is measured afresh from the velocities (see project()).
  const std::size_t n = m_fr.size(), n8 = n - n % 8;
  float* e = m_fe.data();
  float* r = m_fr.data();
  const float* s = m_fs.data();
  const float* t = m_ft.data();
  Float8 acc{};
  for (std::size_t c = 0; c < n8; c += 8) {
    at8(e + c) += alpha * at8(s + c);
    const Float8 rc = at8(r + c) - alpha * at8(t + c);
    at8(r + c) = rc;
    acc += rc * rc;
  }
  float sum = TAKO_SUM_LANES8(acc);
  for (std::size_t c = n8; c < n; ++c) {
    e[c] += alpha * s[c];
    r[c] -= alpha * t[c];
    sum += r[c] * r[c];
  }
  return static_cast<double>(sum);
}

TAKO_FLUID_SIMD
void PressureSolver::addInflowResponse(const Vec3& amount) {
  // φ += Σ_c amount_c · φ_c, in one pass (A φ is then recomputed or follows in rhsAndWarmStart).
  for (std::size_t c = 0; c < 3; ++c)
    if (m_basisPhi[c].size() != m_phi.size() || m_basisA[c].size() != m_phi.size()) return;
  const double a0 = amount.x(), a1 = amount.y(), a2 = amount.z();
  const float* b0 = m_basisPhi[0].data();
  const float* b1 = m_basisPhi[1].data();
  const float* b2 = m_basisPhi[2].data();
  double* phi = m_phi.data();
  const auto d = [](float x) { return static_cast<double>(x); };
  for (std::size_t q = 0; q < m_phi.size(); ++q) phi[q] += (a0 * d(b0[q]) + a1 * d(b1[q])) + a2 * d(b2[q]);
}

void PressureSolver::clearHistory() {
  for (int i = 0; i < kHistory; ++i) {
    m_histX[static_cast<std::size_t>(i)].assign(m_fr.size(), 0.0f);
    m_histAX[static_cast<std::size_t>(i)].assign(m_fr.size(), 0.0f);
  }
  for (auto& row : m_gram) row.fill(0.0);
  m_histUsed.fill(false);
  m_histNext = 0;
  m_histXrFresh = false;
}

TAKO_FLUID_SIMD
const float* PressureSolver::addToHistory() {
  // The correction just found (e, with A e from the inner CG's residuals, below) replaces
  // the oldest, as it is, and the Gram matrix gets its row: X_newᵀ A X_j for the others and
  // X_newᵀ A X_new.
  // Why (round fluid9): rounds 4–8 made each correction A-orthogonal to the ones kept
  // (Gram–Schmidt in the energy inner product), which cost a pass reading every stored
  // vector and writing two (fifteen vectors' worth of reads and writes at three kept);
  // solving the small system G g = Xᵀ r in the projection instead (projectionCoefficients,
  // kHistory × kHistory) costs nothing on the grid, and the store is one pass: e becomes
  // the slot by a swap of buffers (not copied), A e is written, and the dots with the
  // stored A X_j are taken on the way (six streams at three kept, ten at six). The span
  // is the last corrections themselves (the orthogonalised ones carried parts of
  // corrections already dropped).
  // Why (fluid6a): the inner CG's residual is r = r₀ − A e, r₀ the residual it was
  // given (m_r, still the warm start's), so A e = r₀ − r follows from two vectors it has
  // instead of being accumulated in a vector of its own every iteration (one stream
  // less per iteration and in the projection's start). The difference of the two
  // rounds like the accumulated sum (both are the same sums of α·A s, in float).
  constexpr std::size_t H = static_cast<std::size_t>(kHistory);
  const std::size_t slot = static_cast<std::size_t>(m_histNext);
  m_histNext = (m_histNext + 1) % kHistory;
  m_histX[slot].swap(m_fe);
  m_histUsed[slot] = false;
  const std::size_t n = m_fr.size(), n8 = n - n % 8;
  const float* e = m_histX[slot].data();
  const float* r0 = m_r.data();
  const float* rf = m_fr.data();
  float* as = m_histAX[slot].data();
  std::array<const float*, H> ax{};
  for (std::size_t i = 0; i < H; ++i) ax[i] = m_histAX[i].data();
  // (The slot's own A X is read just after it is written: its dot is X_newᵀ A X_new.)
  std::array<Vec8, H> acc{};
  for (std::size_t c = 0; c < n8; c += 8) {
    const Vec8 ec = at8(e + c);
    at8(as + c) = at8(r0 + c) - at8(rf + c);
    for (std::size_t i = 0; i < H; ++i) acc[i] += at8(ax[i] + c) * ec;
  }
  std::array<float, H> dots{};
  for (std::size_t i = 0; i < H; ++i) dots[i] = TAKO_SUM_LANES8(acc[i]);
  for (std::size_t c = n8; c < n; ++c) {
    as[c] = r0[c] - rf[c];
    for (std::size_t i = 0; i < H; ++i) dots[i] += ax[i][c] * e[c];
  }
  for (std::size_t i = 0; i < H; ++i) {
    const double g = m_histUsed[i] || i == slot ? static_cast<double>(dots[i]) : 0.0;
    m_gram[slot][i] = g;
    m_gram[i][slot] = g;
  }
  // A correction with no energy (or none that is finite) adds nothing: the slot stays empty.
  const double norm = m_gram[slot][slot];
  m_histUsed[slot] = std::isfinite(norm) && norm > 0.0;
  return e;
}

std::array<float, PressureSolver::kHistory> PressureSolver::projectionCoefficients(
    const std::array<double, kHistory>& xr) const {
  // The A-orthogonal projection onto span{X_i}: G g = Xᵀ r, G = Xᵀ A X (kHistory², symmetric
  // positive semi-definite), by Cholesky in double, the newest correction first. Why: the
  // stored corrections are alike (successive steps' pressure problems are), so G can be
  // near singular; a slot whose pivot keeps less than 1e-5 of its diagonal is numerically
  // in the span of the newer ones (the float dots carry about 1e-6 of relative error) and
  // is left out of this projection, the oldest first to go.
  constexpr std::size_t H = static_cast<std::size_t>(kHistory);
  std::array<std::size_t, H> order{};
  std::array<std::array<double, H>, H> l{};  // L's rows, in the order's positions
  std::array<double, H> y{};
  std::size_t kept = 0;
  for (std::size_t age = 0; age < H; ++age) {
    const std::size_t k = (static_cast<std::size_t>(m_histNext) + H - 1 - age) % H;
    if (!m_histUsed[k]) continue;
    std::array<double, H> row{};
    double pivot = m_gram[k][k];
    for (std::size_t m = 0; m < kept; ++m) {
      double v = m_gram[k][order[m]];
      for (std::size_t q = 0; q < m; ++q) v -= row[q] * l[m][q];
      row[m] = v / l[m][m];
      pivot -= row[m] * row[m];
    }
    if (!(pivot > 1e-5 * m_gram[k][k])) continue;
    row[kept] = std::sqrt(pivot);
    l[kept] = row;
    double v = xr[k];
    for (std::size_t q = 0; q < kept; ++q) v -= row[q] * y[q];
    y[kept] = v / row[kept];
    order[kept++] = k;
  }
  std::array<float, H> g{};
  std::array<double, H> x{};
  for (std::size_t m = kept; m-- > 0;) {
    double v = y[m];
    for (std::size_t q = m + 1; q < kept; ++q) v -= l[q][m] * x[q];
    x[m] = v / l[m][m];
    g[order[m]] = static_cast<float>(x[m]);
  }
  return g;
}

SolverStats PressureSolver::project(MacVelocity& vel, double tolerance, int maxIterations) {
  return project(vel, tolerance, maxIterations, Vec3::Zero());
}

void PressureSolver::setInflowBasis(const std::array<MacVelocity, 3>& basis) {
  std::vector<double> rhs(m_phi.size(), 0.0), r, phi, aPhi(m_phi.size(), 0.0);
  for (std::size_t c = 0; c < 3; ++c) {
    computeDivergence(basis[c], rhs);
    for (auto& x : rhs) x = -x;
    phi.assign(rhs.size(), 0.0);
    std::swap(phi, m_phi);
    const double bNorm2 = dot(rhs, rhs);
    r = rhs;
    double rNorm2 = bNorm2;
    // Why: the basis is reused every step, so it is solved far tighter than a step.
    if (bNorm2 > 0.0) solve(rhs, r, 1e-20 * bNorm2, 100000, rNorm2);
    std::swap(phi, m_phi);
    // Stored in single precision, and A φ_c of the stored values (so that the warm start's
    // A φ = Σ change_c · A φ_c holds for the φ it adds, to float rounding).
    m_basisPhi[c].resize(phi.size());
    for (std::size_t q = 0; q < phi.size(); ++q) {
      m_basisPhi[c][q] = static_cast<float>(phi[q]);
      phi[q] = static_cast<double>(m_basisPhi[c][q]);
    }
    applyA(phi, aPhi);
    m_basisA[c].resize(phi.size());
    for (std::size_t q = 0; q < phi.size(); ++q) m_basisA[c][q] = static_cast<float>(aPhi[q]);
  }
  m_tValid = false;
}

TAKO_FLUID_SIMD
int PressureSolver::solve(const std::vector<double>& rhs, std::vector<double>& r, double target2, int maxIterations,
                          double& rNorm2) {
  // Mixed-precision iterative refinement: the residual m_r = b − A φ is kept in double
  // with the exact operator; single-precision CG finds a correction e with A e ≈ m_r,
  // φ += e, and the residual is measured afresh in double. Each round's float CG goes
  // down to the target (with 2 % margin for its rounding) or to 1e-4 of where it
  // started (as far as single precision safely goes), so the 1e-3 steps take one round
  // and the tight solves (start-up 1e-8, inflow basis 1e-10) a few. What the caller
  // gets as rNorm2 is always the double residual: the divergence left, exactly.
  int iterations = 0;
  for (int round = 0; round < 100 && rNorm2 > target2 && iterations < maxIterations; ++round) {
    for (std::size_t c = 0; c < r.size(); ++c) m_r[c] = static_cast<float>(r[c]);
    const int done = solveCorrection(std::max(0.98 * 0.98 * target2, 1e-8 * rNorm2), maxIterations - iterations);
    if (done == 0) break;
    iterations += done;
    double* phi = m_phi.data();
    const float* e = m_fe.data();
    for (std::size_t c = 0; c < m_phi.size(); ++c) phi[c] += static_cast<double>(e[c]);
    applyA(m_phi, m_t);
    for (std::size_t c = 0; c < r.size(); ++c) r[c] = rhs[c] - m_t[c];
    rNorm2 = dot(r, r);
  }
  return iterations;
}

TAKO_FLUID_SIMD
int PressureSolver::solveCorrection(double target2, int maxIterations, bool fromHistory) {
  // Preconditioned conjugate gradients (Bridson 2015, Fig. 4.1) in single precision on
  // A e = r from e = 0, or from the projection onto the stored corrections (below);
  // stops when the recurrence residual |r|² ≤ target2.
  const std::size_t n = m_r.size();
  float* r = m_fr.data();
  float* e = m_fe.data();
  constexpr std::size_t H = static_cast<std::size_t>(kHistory);
  bool any = false;
  for (std::size_t i = 0; i < H; ++i) any = any || (fromHistory && m_histUsed[i]);
  const bool xrFresh = m_histXrFresh && fromHistory;
  m_histXrFresh = false;
  if (!any) {
    std::copy(m_r.begin(), m_r.end(), r);
    std::fill_n(e, n, 0.0f);
  } else {
    // Why: successive steps' pressure problems are alike (the same operator, right-hand
    // sides that change a little), so the corrections CG found in the last steps span
    // much of this step's: the A-orthogonal projection of the error onto them (Fischer,
    // "Projection techniques for iterative solution of Ax = b with successive
    // right-hand sides", Comput. Methods Appl. Mech. Engrg. 163, 1998), g = G⁻¹ Xᵀ r with
    // G = Xᵀ A X, is the best start in their span in the energy norm, and it costs two
    // passes instead of CG iterations. CG then starts from e = Σ g_i X_i with
    // r − Σ g_i A X_i.
    const std::size_t n8 = n - n % 8;
    std::array<const float*, H> x{}, ax{};
    for (std::size_t i = 0; i < H; ++i) {
      x[i] = m_histX[i].data();
      ax[i] = m_histAX[i].data();
    }
    // (The first pass reads the residual in place, unless the warm start took the dots
    // already; the second writes the CG's copy.)
    const float* r0 = m_r.data();
    std::array<double, H> xr = m_histXr;
    if (!xrFresh) {
      std::array<Vec8, H> acc{};
      for (std::size_t c = 0; c < n8; c += 8) {
        const Vec8 rc = at8(r0 + c);
        for (std::size_t i = 0; i < H; ++i) acc[i] += at8(x[i] + c) * rc;
      }
      for (std::size_t i = 0; i < H; ++i) {
        float sum = TAKO_SUM_LANES8(acc[i]);
        for (std::size_t c = n8; c < n; ++c) sum += x[i][c] * r0[c];
        xr[i] = static_cast<double>(sum);
      }
    }
    const std::array<float, H> g = projectionCoefficients(xr);
    Vec8 rr8{};
    for (std::size_t c = 0; c < n8; c += 8) {
      Vec8 ec{}, ac{};
      for (std::size_t i = 0; i < H; ++i) {
        ec += g[i] * at8(x[i] + c);
        ac += g[i] * at8(ax[i] + c);
      }
      at8(e + c) = ec;
      const Vec8 rc = at8(r0 + c) - ac;
      at8(r + c) = rc;
      rr8 += rc * rc;
    }
    float rr = TAKO_SUM_LANES8(rr8);
    for (std::size_t c = n8; c < n; ++c) {
      float ec = 0.0f, ac = 0.0f;
      for (std::size_t i = 0; i < H; ++i) {
        ec += g[i] * x[i][c];
        ac += g[i] * ax[i][c];
      }
      e[c] = ec;
      r[c] = r0[c] - ac;
      rr += r[c] * r[c];
    }
    if (static_cast<double>(rr) <= target2) return 0;
  }
  // Why (fluid6c): the preconditioner in two halves around CG's scalars: the forward
  // half gives σ = z·r (so β), the backward half forms z plane by plane and with it the
  // new direction s = z + β s and t = A s (see preconditionedDirection), then the e/r
  // update; the same iteration as Bridson's, in three passes instead of six.
  double sigma = preconditionForward(r);
  double sigmaOld = 0.0;
  int iterations = 0;
  for (int it = 0; it < maxIterations; ++it) {
    const double beta = it == 0 ? 0.0 : sigma / sigmaOld;
    const double st = preconditionedDirection(static_cast<float>(beta), it == 0);
    if (st <= 0.0 || sigma <= 0.0) break;
    iterations = it + 1;
    if (updateCorrection(static_cast<float>(sigma / st)) <= target2) break;
    sigmaOld = sigma;
    sigma = preconditionForward(r);
  }
  return iterations;
}

TAKO_FLUID_SIMD
SolverStats PressureSolver::project(MacVelocity& vel, double tolerance, int maxIterations, const Vec3& inflowChange) {
  SolverStats stats;
  // A φ = −∇·u*: afterwards ∇·(u* − ∇φ) = −(b − A φ), so the CG residual IS the divergence left.
  // Warm start: the pressure that balanced advection last step (without its inflow
  // part: that answered last step's inflow change, which is not repeated) plus the
  // exact response to this step's inflow change; both in one pass, as the difference
  // of the two changes.
  // Why: A φ = m_rhs − m_r from the end of the last solve (the gradient pass's fresh
  // residual; exact but for the single-precision field's rounding), and the basis
  // responses A φ_c are stored, so the warm
  // start's A φ follows in the same pass as the new right-hand side (rhsAndWarmStart)
  // instead of being recomputed; it is recomputed after any change of the operator.
  double rNorm2 = 0.0;
  const bool fused = m_tValid;
  m_histXrFresh = false;  // (set again by the fused pass, which takes the projection's dots)
  const double bNorm2 = fused ? rhsAndWarmStart(vel, inflowChange - m_pendingInflow, rNorm2) : negDivergenceNorm2(vel, m_rhs);
  const double count = static_cast<double>(std::max<std::size_t>(m_fluidCount, 1));
  stats.residualBeforeRms = std::sqrt(bNorm2 / count);
  if (bNorm2 == 0.0) {
    // (the residual no longer pairs with m_rhs: A φ is recomputed next time; φ holds
    // this step's inflow response if the fused pass added it)
    if (fused) m_pendingInflow = inflowChange;
    m_tValid = false;
    m_ghosts = nullptr;  // (not filled: the caller fills them)
    return stats;
  }
  // The tolerance is relative to the divergence before. (What the single-precision field
  // can carry at least, its rounding floor, is reported beside it: see the rounds below.)
  const double target2 = tolerance * tolerance * bNorm2;
  if (!fused) rNorm2 = warmStartResidual(inflowChange - m_pendingInflow);
  m_pendingInflow = inflowChange;
  stats.residualWarmStartRms = std::sqrt(rNorm2 / count);

  // Why: the rounds of solve(), but each round's residual is the divergence of the
  // updated velocities, measured afresh (cheaper than A φ in double, and what
  // divergenceRms() measures, to the float arithmetic's rounding); A φ = b + ∇·u then
  // follows for the next warm start.
  // The first round moves u by the whole φ (warm start and correction), later ones by
  // their correction only.
  // (φ += e is done in the gradient pass, row by row.)
  int iterations = 0;
  const float* correction = nullptr;
  if (rNorm2 > target2 && maxIterations > 0) {
    iterations += solveCorrection(std::max(0.98 * 0.98 * target2, 1e-8 * rNorm2), maxIterations, true);
    correction = iterations > 0 ? addToHistory() : m_fe.data();
  }
  rNorm2 = gradientAndResidual(vel, m_phi.data(), correction);
  for (int round = 1; round < 100 && rNorm2 > target2 && iterations < maxIterations; ++round) {
    const int done = solveCorrection(std::max(0.98 * 0.98 * target2, 1e-8 * rNorm2), maxIterations - iterations);
    if (done == 0) break;
    iterations += done;
    double* phi = m_phi.data();
    const float* e = m_fe.data();
    for (std::size_t c = 0; c < m_phi.size(); ++c) phi[c] += static_cast<double>(e[c]);
    // (the correction widened to double first: the gradient pass is compiled for one type)
    m_correction.resize(m_phi.size());
    for (std::size_t c = 0; c < m_phi.size(); ++c) m_correction[c] = static_cast<double>(e[c]);
    const double before2 = rNorm2;
    rNorm2 = gradientAndResidual(vel, m_correction.data());
    // Why: a round that does not take at least a tenth off the divergence has met the
    // single-precision field's own rounding (SolverStats::residualFloorRms estimates it):
    // the correction it found is below what the face values can carry, and more rounds
    // would chase that rounding. Only a flow with almost nothing to remove (steady, no
    // gusts) gets there; in any gusty wind the tolerance ends the solve first.
    if (rNorm2 > 0.81 * before2) break;
  }
  stats.iterations = iterations;
  stats.residualAfterRms = std::sqrt(rNorm2 / count);
  stats.residualFloorRms = std::sqrt(m_floor2 / count);
  if (m_ghosts != nullptr) m_ghosts->fresh = true;
  m_ghosts = nullptr;
  return stats;
}

double PressureSolver::divergenceRms(const MacVelocity& vel) const {
  std::vector<double> div(m_phi.size(), 0.0);
  computeDivergence(vel, div);
  double sum = 0.0;
  for (double d : div) sum += d * d;
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(m_fluidCount, 1)));
}

void PressureSolver::hashInto(StateHash& h) const {
  for (double p : m_phi) h.add(p);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kHistory); ++i) {
    h.add(m_histUsed[i] ? 1 : 0);
    for (double gij : m_gram[i]) h.add(gij);
    for (float x : m_histX[i]) h.add(static_cast<double>(x));
    for (float x : m_histAX[i]) h.add(static_cast<double>(x));
  }
  h.add(m_histNext);
}

}  // namespace tako::fluid
