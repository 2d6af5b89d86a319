// fluid/ProjectPasses (private): the projection's passes outside the CG iterations,
// each fused so that the grid is read once where project() used to read it two to
// four times: the right-hand side with its norm, the warm start with its residual, and
// the gradient step with the fresh divergence measurement. Same operations in the same
// order as the separate passes they replace, so the same result bit for bit.

#include "PressureSolver.h"

#include "Simd.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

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
using Float4 = float __attribute__((vector_size(16)));
using Bits4 = std::uint32_t __attribute__((vector_size(16)));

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

// One row of r = −∇·u (the right-hand side, and the fresh residual after the gradient
// step): ur (nx + 1 x-faces), vr/vr1 (the y-faces below/above), wr/wr1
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
  for (; i < nx; ++i)
    out[i] = -(f[i] * ((ur[i + 1] - ur[i]) * ihx + (vr1[i] - vr[i]) * ihy + (wr1[i] - wr[i]) * ihz));
}

// Why: the ghost rows and planes of one component on the padded lattice repeat the
// nearest edge row or plane (reading a ghost = clamping the index); the ghost columns
// were written with their rows. sx × rows × planes samples.
void fillGhostRowsAndPlanes(float* f, int sx, int rows, int planes, std::ptrdiff_t sy, std::ptrdiff_t sz) {
  const auto row = [&](int j, int k) { return f + sy * (j + 1) + sz * (k + 1); };  // its slot i = −1
  const std::size_t rowBytes = sizeof(float) * static_cast<std::size_t>(sx + 2);
  for (int k = 0; k < planes; ++k) {
    std::memcpy(row(-1, k), row(0, k), rowBytes);
    std::memcpy(row(rows, k), row(rows - 1, k), rowBytes);
  }
  for (int j = -1; j <= rows; ++j) {
    std::memcpy(row(j, -1), row(j, 0), rowBytes);
    std::memcpy(row(j, planes), row(j, planes - 1), rowBytes);
  }
}

// One row of n faces of a component moved by the pressure gradient: f −= mask·(p − p_back)/h
// (p at the row's cells, p_back at the cells `back` slots before them), as before:
// f[i] − ((mask[i]·(p[i] − p[i − back]))·(1/h)).
inline __attribute__((always_inline)) void moveFaces(double* __restrict f, const double* __restrict mask,
                                                     const double* __restrict p, std::ptrdiff_t back, double ih, int n) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const Double4 d = Double4(at4(p + i)) - Double4(at4(p + i - back));
    at4(f + i) = Double4(at4(f + i)) - (Double4(at4(mask + i)) * d) * ih;
  }
  for (; i < n; ++i) f[i] -= mask[i] * (p[i] - p[i - back]) * ih;
}

// Four floats read as four doubles (exact). A macro: a 32-byte vector is never returned by value.
#define TAKO_WIDEN4(p) __builtin_convertvector(load4f(p), Double4)
inline Float4 load4f(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline double sumLanes(const Double4& s) { return (s[0] + s[1]) + (s[2] + s[3]); }

}  // namespace

TAKO_FLUID_SIMD
double PressureSolver::negDivergenceNorm2(const MacVelocity& g, std::vector<double>& out) const {
  // out = −∇·u on the fluid cells (computeDivergence, negated) and |out|² in one pass.
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  const int nx = m_nx, ny = m_ny, nz = m_nz;
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  const std::ptrdiff_t uRow = nx + 1, vRow = nx, wRow = nx;
  const std::ptrdiff_t uPlane = uRow * ny, vPlane = vRow * (ny + 1), wPlane = wRow * ny;
  const double* const u = g.u.data();
  const double* const v = g.v.data();
  const double* const w = g.w.data();
  const double* const fluid = m_fluid.data();
  double* const o = out.data();
  Double4 s{};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t c0 = 1 + sy * (j + 1) + sz * (k + 1);  // padded(0, j, k)
      const std::ptrdiff_t qu = uRow * j + uPlane * k, qv = vRow * j + vPlane * k, qw = wRow * j + wPlane * k;
      negDivergenceRow(u + qu, v + qv, v + qv + vRow, w + qw, w + qw + wPlane, fluid + c0, ihx, ihy, ihz, nx, o + c0);
      addSquares(o, static_cast<std::size_t>(c0), static_cast<std::size_t>(nx), s);
    }
  return sumLanes(s);
}

double PressureSolver::warmStartResidual(const Vec3& amount) {
  // The warm start where A φ is not known (the first step, or the operator changed):
  // φ += Σ_c amount_c·φ_c, A φ afresh, r = b − A φ, and |r|² (dot).
  addInflowResponse(amount);
  applyA(m_phi, m_t);
  m_tValid = true;
  for (std::size_t c = 0; c < m_r.size(); ++c) m_r[c] = m_rhs[c] - m_t[c];
  return dot(m_r, m_r);
}

TAKO_FLUID_SIMD
double PressureSolver::rhsAndWarmStart(const MacVelocity& g, const Vec3& amount, double& rNorm2) {
  // Why: the gradient pass used to store A φ = b − r for the warm start (a vector
  // written and read back every step): now the new right-hand side goes to a second
  // vector, and the warm start forms A φ from the old b and r where it needs it (the
  // same expression, so the same values bit for bit), then the two right-hand sides
  // swap. The warm start's streams are as many as before, and the gradient pass writes
  // one vector less. One long loop over the padded grid (ghosts are 0 in every vector
  // here): per row it would be short at 16³, with sixteen streams and their set-up.
  const double bNorm2 = negDivergenceNorm2(g, m_rhsNext);
  bool basis = true;
  for (std::size_t c = 0; c < 3; ++c)
    basis = basis && m_basisPhi[c].size() == m_phi.size() && m_basisA[c].size() == m_phi.size();
  const double* rhsOld = m_rhs.data();
  const double* rhs = m_rhsNext.data();
  double* r = m_r.data();
  const std::size_t n = m_phi.size(), n4 = n - n % 4;
  Double4 s{};
  if (!basis) {
    for (std::size_t c = 0; c < n4; c += 4) {
      const Double4 tc = Double4(at4(rhsOld + c)) - Double4(at4(r + c));
      const Double4 rc = Double4(at4(rhs + c)) - tc;
      at4(r + c) = rc;
      s += rc * rc;
    }
    for (std::size_t c = n4; c < n; ++c) {
      r[c] = rhs[c] - (rhsOld[c] - r[c]);
      s[0] += r[c] * r[c];
    }
  } else {
    const double a0 = amount.x(), a1 = amount.y(), a2 = amount.z();
    const double* b0 = m_basisPhi[0].data();
    const double* b1 = m_basisPhi[1].data();
    const double* b2 = m_basisPhi[2].data();
    const double* t0 = m_basisA[0].data();
    const double* t1 = m_basisA[1].data();
    const double* t2 = m_basisA[2].data();
    double* phi = m_phi.data();
    for (std::size_t c = 0; c < n4; c += 4) {
      at4(phi + c) += (a0 * Double4(at4(b0 + c)) + a1 * Double4(at4(b1 + c))) + a2 * Double4(at4(b2 + c));
      const Double4 tc = (Double4(at4(rhsOld + c)) - Double4(at4(r + c))) +
                         ((a0 * Double4(at4(t0 + c)) + a1 * Double4(at4(t1 + c))) + a2 * Double4(at4(t2 + c)));
      const Double4 rc = Double4(at4(rhs + c)) - tc;
      at4(r + c) = rc;
      s += rc * rc;
    }
    for (std::size_t c = n4; c < n; ++c) {
      phi[c] += (a0 * b0[c] + a1 * b1[c]) + a2 * b2[c];
      const double tc = (rhsOld[c] - r[c]) + ((a0 * t0[c] + a1 * t1[c]) + a2 * t2[c]);
      r[c] = rhs[c] - tc;
      s[0] += r[c] * r[c];
    }
  }
  m_rhs.swap(m_rhsNext);
  rNorm2 = sumLanes(s);
  return bNorm2;
}

// One row of a component into the padded lattice, in single precision, with its two ghost
// columns, and the largest |value| so far (on the floats' bit patterns with the sign
// cleared: for finite floats their order is the integers' order, and an integer maximum
// vectorises where a floating-point one does not). Explicit four-lane vectors; the
// narrowing rounds to nearest like static_cast<float>.
inline __attribute__((always_inline)) void publishRow(const double* __restrict src, int n, float* __restrict dst,
                                                      Bits4& biggest) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const Float4 f = __builtin_convertvector(Double4(at4(src + i)), Float4);
    std::memcpy(dst + i, &f, sizeof f);
    const Bits4 b = __builtin_bit_cast(Bits4, f) & 0x7fffffffu;
    biggest = biggest > b ? biggest : b;
  }
  for (; i < n; ++i) {
    dst[i] = static_cast<float>(src[i]);
    biggest[0] = std::max(biggest[0], std::bit_cast<std::uint32_t>(dst[i]) & 0x7fffffffu);
  }
  dst[-1] = dst[0];
  dst[n] = dst[n - 1];
}

inline float largest(const Bits4& b) {
  return std::bit_cast<float>(std::max(std::max(b[0], b[1]), std::max(b[2], b[3])));
}

TAKO_FLUID_SIMD
double PressureSolver::gradientAndResidual(MacVelocity& vel, double* p, const float* add) {
  // Why: u ← u − ∇p on the faces where the gradient acts (the masks; a ghost's p = 0 is
  // the outflow's ambient pressure), in double, and the fresh measurement of what divergence is
  // left (computeDivergence), in one sweep over the cell rows: row (j, k) moves its
  // x-faces, its upper y-faces (row j + 1) and its upper z-faces (plane k + 1); the
  // lower ones were moved by the rows before it (or, for j = 0 and k = 0, first), so
  // the row's six faces are final when its divergence is taken, still in the cache.
  // Then r = −∇·u and |r|², as project()'s measurement did (A φ = b − r for the next
  // warm start follows from r there). Each face moves once, u −= mask·(p_c − p_c−1)/h as before.
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  // (Sizes and strides in locals, pointers advanced per row: the rows are short at 16³,
  // and their set-up, not their arithmetic, was most of the pass.)
  const int nx = m_nx, ny = m_ny, nz = m_nz;
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  const std::ptrdiff_t uRow = nx + 1, vRow = nx, wRow = nx;
  const std::ptrdiff_t uPlane = uRow * ny, vPlane = vRow * (ny + 1), wPlane = wRow * ny;
  double* const u = vel.u.data();
  double* const v = vel.v.data();
  double* const w = vel.w.data();
  const double* const gu = m_uGrad.data();
  const double* const gv = m_vGrad.data();
  const double* const gw = m_wGrad.data();
  const double* const fluid = m_fluid.data();
  double* const r = m_r.data();
  // The single-precision copies for the next advection (see PaddedCopies), row by row as
  // the rows become final.
  PaddedCopies* const copies = m_copies;
  const std::ptrdiff_t csy = copies != nullptr ? copies->sy : 0, csz = copies != nullptr ? copies->sz : 0;
  const auto slot = [csy, csz](float* f, int j, int k) { return f + 1 + csy * (j + 1) + csz * (k + 1); };
  // Why (fluid6a): with `add` (the inner CG's correction e), p += e is done here, a row
  // at a time just before a row first reads it (plane 0 first, then each row's plane-ahead
  // row as the row is reached; the other rows it reads are in its own plane, done
  // already), instead of in a pass of its own over φ. The same sums, bit for bit.
  const auto addRow = [p, add, nx](std::ptrdiff_t c0) __attribute__((always_inline)) {
    double* __restrict pr = p + c0;
    const float* __restrict er = add + c0;
    int i = 0;
    for (; i + 4 <= nx; i += 4) at4(pr + i) = Double4(at4(pr + i)) + TAKO_WIDEN4(er + i);
    for (; i < nx; ++i) pr[i] += static_cast<double>(er[i]);
  };
  if (add != nullptr)
    for (int j = 0; j < ny; ++j) addRow(1 + sy * (j + 1) + sz);
  Bits4 bigU{}, bigV{}, bigW{};
  Double4 s{};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t c0 = 1 + sy * (j + 1) + sz * (k + 1);  // padded(0, j, k)
      const std::ptrdiff_t qu = uRow * j + uPlane * k, qv = vRow * j + vPlane * k, qw = wRow * j + wPlane * k;
      if (add != nullptr && k + 1 < nz) addRow(c0 + sz);
      // The row's lower y-faces (j = 0 only) and lower z-faces (k = 0 only), then its
      // x-faces, upper y-faces (row j + 1) and upper z-faces (plane k + 1).
      if (j == 0) {
        moveFaces(v + qv, gv + qv, p + c0, sy, ihy, nx);
        if (copies != nullptr) publishRow(v + qv, nx, slot(copies->v, 0, k), bigV);
      }
      if (k == 0) {
        moveFaces(w + qw, gw + qw, p + c0, sz, ihz, nx);
        if (copies != nullptr) publishRow(w + qw, nx, slot(copies->w, j, 0), bigW);
      }
      moveFaces(u + qu, gu + qu, p + c0, 1, ihx, nx + 1);
      moveFaces(v + qv + vRow, gv + qv + vRow, p + c0 + sy, sy, ihy, nx);
      moveFaces(w + qw + wPlane, gw + qw + wPlane, p + c0 + sz, sz, ihz, nx);
      if (copies != nullptr) {
        publishRow(u + qu, nx + 1, slot(copies->u, j, k), bigU);
        publishRow(v + qv + vRow, nx, slot(copies->v, j + 1, k), bigV);
        publishRow(w + qw + wPlane, nx, slot(copies->w, j, k + 1), bigW);
      }
      negDivergenceRow(u + qu, v + qv, v + qv + vRow, w + qw, w + qw + wPlane, fluid + c0, ihx, ihy, ihz, nx, r + c0);
      addSquares(r, static_cast<std::size_t>(c0), static_cast<std::size_t>(nx), s);
    }
  if (copies != nullptr) {
    fillGhostRowsAndPlanes(copies->u, nx + 1, ny, nz, csy, csz);
    fillGhostRowsAndPlanes(copies->v, nx, ny + 1, nz, csy, csz);
    fillGhostRowsAndPlanes(copies->w, nx, ny, nz + 1, csy, csz);
    copies->maxAbsMps = {static_cast<double>(largest(bigU)), static_cast<double>(largest(bigV)),
                         static_cast<double>(largest(bigW))};
  }
  return sumLanes(s);
}

}  // namespace tako::fluid
