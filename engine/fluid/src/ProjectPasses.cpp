// fluid/ProjectPasses (private): the projection's passes outside the CG iterations,
// each fused so that the grid is read once where project() used to read it two to
// four times: the right-hand side with its norm, the warm start with its residual, and
// the gradient step with the fresh divergence measurement. Same operations in the same
// order as the separate passes they replace, so the same result bit for bit.

#include "PressureSolver.h"

#include "Simd.h"

#include <cstdint>

namespace tako::fluid {

namespace {

// Four doubles as a value, and four doubles at any double address read and written in
// place (the type may alias double and needs only double alignment). Explicit vectors:
// GCC does not vectorise a helper's loop inlined into a target clone, and these loops
// must run vectorised in both clones. They never cross a function boundary by value
// (without AVX that would change the ABI).
using Double4 = double __attribute__((vector_size(32)));
using Double4u = double __attribute__((vector_size(32), aligned(8), may_alias));
inline const Double4u& at4(const double* p) { return *reinterpret_cast<const Double4u*>(p); }
inline Double4u& at4(double* p) { return *reinterpret_cast<Double4u*>(p); }

using Long4 = std::int64_t __attribute__((vector_size(32)));

// Why: the squared norm is summed exactly as PressureSolver::dot sums it: four partial
// sums, x[c] going to sum c mod 4, each in increasing c (then (s0 + s1) + (s2 + s3)).
// Here lane l of `s` is sum l. Rows are added one at a time as they are computed, in
// the aligned groups of four that dot() uses, the group's slots outside the row
// [c0, c0 + len) masked to zero (a zero term changes no sum; the cells never visited
// are the ghosts, zero in the vectors these norms are taken of).
inline __attribute__((always_inline)) void addSquares(const double* x, std::size_t c0, std::size_t len, Double4& s) {
  const std::int64_t begin = static_cast<std::int64_t>(c0), end = static_cast<std::int64_t>(c0 + len);
  for (std::int64_t g = begin & ~std::int64_t{3}; g < end; g += 4) {
    const Long4 lane = Long4{0, 1, 2, 3} + g;
    const Double4 v = at4(x + g);
    s += ((lane >= begin) & (lane < end)) ? v * v : Double4{};
  }
}

// One row of r = −∇·u: ur (nx + 1 x-faces), vr/vr1 (the y-faces below/above), wr/wr1
// (behind/in front), f the fluid mask, the same expression as computeDivergence's.
inline __attribute__((always_inline)) void negDivergenceRow(const double* __restrict ur, const double* __restrict vr,
                                                            const double* __restrict vr1, const double* __restrict wr,
                                                            const double* __restrict wr1, const double* __restrict f,
                                                            double ihx, double ihy, double ihz, int nx, double* __restrict out) {
  int i = 0;
  for (; i + 4 <= nx; i += 4) {
    const Double4 du = Double4(at4(ur + i + 1)) - Double4(at4(ur + i));
    const Double4 dv = Double4(at4(vr1 + i)) - Double4(at4(vr + i));
    const Double4 dw = Double4(at4(wr1 + i)) - Double4(at4(wr + i));
    at4(out + i) = -(Double4(at4(f + i)) * ((du * ihx + dv * ihy) + dw * ihz));
  }
  for (; i < nx; ++i) out[i] = -(f[i] * ((ur[i + 1] - ur[i]) * ihx + (vr1[i] - vr[i]) * ihy + (wr1[i] - wr[i]) * ihz));
}

inline double sumLanes(const Double4& s) { return (s[0] + s[1]) + (s[2] + s[3]); }

}  // namespace

TAKO_FLUID_SIMD
double PressureSolver::negDivergenceNorm2(const MacVelocity& g, std::vector<double>& out) const {
  // out = −∇·u on the fluid cells (computeDivergence, negated) and |out|² in one pass.
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  const double* u = g.u.data();
  const double* v = g.v.data();
  const double* w = g.w.data();
  Double4 s{};
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const double* ur = u + g.uIndex(0, j, k);
      const double* vr = v + g.vIndex(0, j, k);
      const double* vr1 = v + g.vIndex(0, j + 1, k);
      const double* wr = w + g.wIndex(0, j, k);
      const double* wr1 = w + g.wIndex(0, j, k + 1);
      const std::size_t c0 = padded(0, j, k);
      negDivergenceRow(ur, vr, vr1, wr, wr1, m_fluid.data() + c0, ihx, ihy, ihz, m_nx, out.data() + c0);
      addSquares(out.data(), c0, static_cast<std::size_t>(m_nx), s);
    }
  return sumLanes(s);
}

TAKO_FLUID_SIMD
double PressureSolver::warmStartResidual(const Vec3& amount) {
  // Why: the warm start's three passes in one: φ += Σ_c amount_c·φ_c and A φ with it
  // (addInflowResponse), r = b − A φ, and |r|² (dot). Needs the basis and a valid A φ;
  // otherwise the passes run one by one.
  bool basis = m_tValid;
  for (std::size_t c = 0; c < 3; ++c)
    basis = basis && m_basisPhi[c].size() == m_phi.size() && m_basisA[c].size() == m_phi.size();
  if (!basis) {
    addInflowResponse(amount);
    if (!m_tValid) applyA(m_phi, m_t);
    m_tValid = true;
    for (std::size_t c = 0; c < m_r.size(); ++c) m_r[c] = m_rhs[c] - m_t[c];
    return dot(m_r, m_r);
  }
  const double a0 = amount.x(), a1 = amount.y(), a2 = amount.z();
  const double* b0 = m_basisPhi[0].data();
  const double* b1 = m_basisPhi[1].data();
  const double* b2 = m_basisPhi[2].data();
  const double* t0 = m_basisA[0].data();
  const double* t1 = m_basisA[1].data();
  const double* t2 = m_basisA[2].data();
  const double* rhs = m_rhs.data();
  double* phi = m_phi.data();
  double* t = m_t.data();
  double* r = m_r.data();
  const std::size_t n = m_phi.size(), n4 = n - n % 4;
  Double4 s{};
  for (std::size_t c = 0; c < n4; c += 4) {
    at4(phi + c) += (a0 * Double4(at4(b0 + c)) + a1 * Double4(at4(b1 + c))) + a2 * Double4(at4(b2 + c));
    const Double4 tc = Double4(at4(t + c)) + ((a0 * Double4(at4(t0 + c)) + a1 * Double4(at4(t1 + c))) + a2 * Double4(at4(t2 + c)));
    at4(t + c) = tc;
    const Double4 rc = Double4(at4(rhs + c)) - tc;
    at4(r + c) = rc;
    s += rc * rc;
  }
  for (std::size_t c = n4; c < n; ++c) {
    phi[c] += (a0 * b0[c] + a1 * b1[c]) + a2 * b2[c];
    t[c] += (a0 * t0[c] + a1 * t1[c]) + a2 * t2[c];
    r[c] = rhs[c] - t[c];
    s[0] += r[c] * r[c];
  }
  return sumLanes(s);
}

TAKO_FLUID_SIMD
double PressureSolver::gradientAndResidual(MacVelocity& vel, const double* p) {
  // Why: u ← u − ∇p on the faces where the gradient acts (the masks; a ghost's p = 0 is
  // the outflow's ambient pressure), in double, and the fresh measurement of what divergence is
  // left (computeDivergence), in one sweep over the cell rows: row (j, k) moves its
  // x-faces, its upper y-faces (row j + 1) and its upper z-faces (plane k + 1); the
  // lower ones were moved by the rows before it (or, for j = 0 and k = 0, first), so
  // the row's six faces are final when its divergence is taken, still in the cache.
  // Then r = −∇·u, A φ = b − r (kept for the next warm start) and |r|², as project()'s
  // measurement did. Each face moves once, u −= mask·(p_c − p_c−1)/h as before.
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  double* u = vel.u.data();
  double* v = vel.v.data();
  double* w = vel.w.data();
  Double4 s{};
  for (int k = 0; k < m_nz; ++k)
    for (int j = 0; j < m_ny; ++j) {
      const std::size_t c0 = padded(0, j, k);
      // The row's lower y-faces (j = 0 only) and lower z-faces (k = 0 only), then its
      // x-faces, upper y-faces and upper z-faces.
      if (j == 0) {
        double* vr = v + vel.vIndex(0, 0, k);
        const double* gm = m_vGrad.data() + vel.vIndex(0, 0, k);
        for (int i = 0; i < m_nx; ++i) {
          const std::size_t c = c0 + static_cast<std::size_t>(i);
          vr[i] -= gm[i] * (p[c] - p[c - m_sy]) * ihy;
        }
      }
      if (k == 0) {
        double* wr = w + vel.wIndex(0, j, 0);
        const double* gm = m_wGrad.data() + vel.wIndex(0, j, 0);
        for (int i = 0; i < m_nx; ++i) {
          const std::size_t c = c0 + static_cast<std::size_t>(i);
          wr[i] -= gm[i] * (p[c] - p[c - m_sz]) * ihz;
        }
      }
      double* ur = u + vel.uIndex(0, j, k);
      const double* gu = m_uGrad.data() + vel.uIndex(0, j, k);
      for (int i = 0; i <= m_nx; ++i) {
        const std::size_t c = c0 + static_cast<std::size_t>(i);
        ur[i] -= gu[i] * (p[c] - p[c - 1]) * ihx;
      }
      {
        const std::size_t c1 = padded(0, j + 1, k);
        double* vr = v + vel.vIndex(0, j + 1, k);
        const double* gm = m_vGrad.data() + vel.vIndex(0, j + 1, k);
        for (int i = 0; i < m_nx; ++i) {
          const std::size_t c = c1 + static_cast<std::size_t>(i);
          vr[i] -= gm[i] * (p[c] - p[c - m_sy]) * ihy;
        }
      }
      {
        const std::size_t c1 = padded(0, j, k + 1);
        double* wr = w + vel.wIndex(0, j, k + 1);
        const double* gm = m_wGrad.data() + vel.wIndex(0, j, k + 1);
        for (int i = 0; i < m_nx; ++i) {
          const std::size_t c = c1 + static_cast<std::size_t>(i);
          wr[i] -= gm[i] * (p[c] - p[c - m_sz]) * ihz;
        }
      }
      const double* vr = v + vel.vIndex(0, j, k);
      const double* vr1 = v + vel.vIndex(0, j + 1, k);
      const double* wr = w + vel.wIndex(0, j, k);
      const double* wr1 = w + vel.wIndex(0, j, k + 1);
      double* __restrict r = m_r.data() + c0;
      double* __restrict t = m_t.data() + c0;
      const double* __restrict rhs = m_rhs.data() + c0;
      negDivergenceRow(ur, vr, vr1, wr, wr1, m_fluid.data() + c0, ihx, ihy, ihz, m_nx, r);
      for (int i = 0; i < m_nx; ++i) t[i] = rhs[i] - r[i];
      addSquares(m_r.data(), c0, static_cast<std::size_t>(m_nx), s);
    }
  return sumLanes(s);
}

}  // namespace tako::fluid
