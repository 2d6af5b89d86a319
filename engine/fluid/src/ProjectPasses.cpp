// fluid/ProjectPasses (private): the projection's passes outside the CG iterations,
// each fused so that the grid is read once where project() used to read it two to
// four times: the right-hand side with its norm, the warm start with its residual, and
// the gradient step with the fresh divergence measurement, the single-precision floor
// estimate and the ghost slots for the next advection. In single precision like the
// field (round fluid7), but φ, whose differences move the faces, and the norms' sums.

#include "PressureSolver.h"

#include "Simd.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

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

// Four floats as a value, read and written at any float address; four floats read as four
// doubles (exact; a macro: a 32-byte vector is never returned by value).
inline Float4 load4f(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4f(float* p, Float4 v) { std::memcpy(p, &v, sizeof v); }
// (Written lane by lane: GCC 12 compiles that to one widening load in the AVX2 clone,
// vcvtps2pd from memory; __builtin_convertvector to two half conversions and an insert.)
#define TAKO_WIDEN4L(p)                                                                             \
  Double4 {                                                                                          \
    static_cast<double>((p)[0]), static_cast<double>((p)[1]), static_cast<double>((p)[2]), static_cast<double>((p)[3]) \
  }

// Eight floats at any float address, read and written in place (as at4), for the rows
// that are whole blocks of eight (16, 24, 32, 64, 128 cells: the benchmark's and the
// environments' sizes).
using Float8 = float __attribute__((vector_size(32)));
using Float8u = float __attribute__((vector_size(32), aligned(4), may_alias));
inline const Float8u& at8(const float* p) { return *reinterpret_cast<const Float8u*>(p); }
inline Float8u& at8(float* p) { return *reinterpret_cast<Float8u*>(p); }

// One row of n faces of a component moved by the pressure gradient, in single precision:
// f −= mask·float(p − p_back)·(1/h) (p at the row's cells, p_back at the cells `back` slots
// before them; the pressure difference in double, since φ is), folding the new values'
// |value| bits into `biggest` (for finite floats their order is the integers' order).
inline __attribute__((always_inline)) void moveFacesF(float* __restrict f, const float* __restrict mask,
                                                      const double* __restrict p, std::ptrdiff_t back, float ih, int n,
                                                      Bits4& biggest) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const Double4 d = Double4(at4(p + i)) - Double4(at4(p + i - back));
    const Float4 df = __builtin_convertvector(d, Float4);
    const Float4 nf = load4f(f + i) - (load4f(mask + i) * df) * ih;
    std::memcpy(f + i, &nf, sizeof nf);
    const Bits4 b = __builtin_bit_cast(Bits4, nf) & 0x7fffffffu;
    biggest = biggest > b ? biggest : b;
  }
  for (; i < n; ++i) {
    f[i] -= mask[i] * static_cast<float>(p[i] - p[i - back]) * ih;
    biggest[0] = std::max(biggest[0], std::bit_cast<std::uint32_t>(f[i]) & 0x7fffffffu);
  }
}

// negDivergenceRowF for nx a multiple of 8 (the same expression lane by lane).
inline __attribute__((always_inline)) void negDivergenceRow8(const float* ur, const float* vr, const float* vr1,
                                                             const float* wr, const float* wr1, const float* f, float ihx,
                                                             float ihy, float ihz, int nx, float* out) {
  for (int i = 0; i < nx; i += 8) {
    const Float8 du = Float8(at8(ur + i + 1)) - Float8(at8(ur + i));
    const Float8 dv = Float8(at8(vr1 + i)) - Float8(at8(vr + i));
    const Float8 dw = Float8(at8(wr1 + i)) - Float8(at8(wr + i));
    at8(out + i) = -(Float8(at8(f + i)) * ((du * ihx + dv * ihy) + dw * ihz));
  }
}

// Four faces f moved by the pressure differences d (double): f − mask·float(d)·(1/h), as
// moveFacesF computes them; and the new values' |value| bits folded into `biggest`.
inline __attribute__((always_inline)) Float4 moved4(const float* f, const float* mask, const Double4& d, float ih) {
  return load4f(f) - (load4f(mask) * __builtin_convertvector(d, Float4)) * ih;
}
inline __attribute__((always_inline)) void keepLargest(Bits4& biggest, Float4 x) {
  const Bits4 b = __builtin_bit_cast(Bits4, x) & 0x7fffffffu;
  biggest = biggest > b ? biggest : b;
}

// The 16³ grid's sizes and strides as compile-time constants (the padded cell grid's
// rows of 16 + 2, the field's lattice's of 16 + 3), for the loops specialised to it.
constexpr std::integral_constant<int, 16> k16{};
constexpr std::integral_constant<std::ptrdiff_t, 18> kPaddedRow16{};
constexpr std::integral_constant<std::ptrdiff_t, 18 * 18> kPaddedPlane16{};
constexpr std::integral_constant<std::ptrdiff_t, 19> kFieldRow16{};
constexpr std::integral_constant<std::ptrdiff_t, 19 * 19> kFieldPlane16{};
inline bool isGrid16(int nx, int ny, int nz, std::ptrdiff_t sy, std::ptrdiff_t sz, std::ptrdiff_t fy, std::ptrdiff_t fz) {
  return nx == 16 && ny == 16 && nz == 16 && sy == kPaddedRow16 && sz == kPaddedPlane16 && fy == kFieldRow16 &&
         fz == kFieldPlane16;
}

// One row of r = −∇·u in single precision (the right-hand side, and the fresh residual
// after the gradient step): ur (nx + 1 x-faces), vr/vr1 (the y-faces below/above), wr/wr1
// (behind/in front), f the fluid mask. The differences of close face values are exact;
// each product and sum rounds to 2⁻²⁴ of itself (the tests bound the difference from a
// double measurement by 5·2⁻²⁴·Σ|term|).
inline __attribute__((always_inline)) void negDivergenceRowF(const float* __restrict ur, const float* __restrict vr,
                                                             const float* __restrict vr1, const float* __restrict wr,
                                                             const float* __restrict wr1, const float* __restrict f,
                                                             float ihx, float ihy, float ihz, int nx, float* __restrict out) {
  int i = 0;
  for (; i + 4 <= nx; i += 4) {
    const Float4 du = load4f(ur + i + 1) - load4f(ur + i);
    const Float4 dv = load4f(vr1 + i) - load4f(vr + i);
    const Float4 dw = load4f(wr1 + i) - load4f(wr + i);
    const Float4 o = -(load4f(f + i) * ((du * ihx + dv * ihy) + dw * ihz));
    std::memcpy(out + i, &o, sizeof o);
  }
  for (; i < nx; ++i) out[i] = -(f[i] * ((ur[i + 1] - ur[i]) * ihx + (vr1[i] - vr[i]) * ihy + (wr1[i] - wr[i]) * ihz));
}

// (zeroGap's long gaps, out of line: once per plane.)
__attribute__((noinline)) void zeroSlots(float* x, std::ptrdiff_t from, std::ptrdiff_t to) {
  for (std::ptrdiff_t c = from; c < to; ++c) x[c] = 0.0f;
}

// Why: |x|² of a single-precision vector summed in its aligned groups of eight, in index
// order, each value widened before it is squared, lanes 0–3 of each group into s0 and
// 4–7 into s1 (two chains of additions: one waited on its own latency, 4 cycles a group;
// rhsAndWarmStart sums the same way). A cursor g (a multiple of 8) follows a row pass:
// once the rows are written up to `to` and every slot between them is 0 (zeroGap), the
// groups below `to` are final and are added unmasked, while they are still in the cache.
// (Until round fluid9 each row re-read its own groups with the slots outside the row
// masked to zero: the same sums, bit for bit, since the masked lanes and the gaps add +0.)
inline __attribute__((always_inline)) void addSquaresUpTo(const float* x, std::ptrdiff_t& g, std::ptrdiff_t to,
                                                          Double4& s0, Double4& s1) {
  for (; g + 8 <= to; g += 8) {
    const Double4 a = TAKO_WIDEN4L(x + g), b = TAKO_WIDEN4L(x + g + 4);
    s0 += a * a;
    s1 += b * b;
  }
}

// The slots [from, to) of a row pass's output that lie between its rows (the padded grid's
// ghosts) set to 0, so that addSquaresUpTo may add them: they are 0 in these vectors
// anyway, and this keeps the norm right whatever another pass left there. (Between two
// rows of a plane the gap is the two ghost columns: two stores, not a call to memset,
// around which every vector register would be saved.)
inline __attribute__((always_inline)) void zeroGap(float* x, std::ptrdiff_t from, std::ptrdiff_t to) {
  if (to - from == 2) {
    x[from] = 0.0f;
    x[from + 1] = 0.0f;
  } else {
    zeroSlots(x, from, to);
  }
}

// body(j, k, c0, q) for the cell rows of a grid of my × mz rows in order, c0 the row's first
// padded cell (padded(0, j, k)) and q its first field slot (slot(0, j, k), from q0), both
// advanced rather than recomputed: the rows are short at 16³ and their set-up was much of
// a pass. (For the 16³ grid the sizes and strides come in as constants.)
template <typename Body>
inline __attribute__((always_inline)) void forEachRow(int my, int mz, std::ptrdiff_t py, std::ptrdiff_t pz,
                                                      std::ptrdiff_t ly, std::ptrdiff_t lz, std::ptrdiff_t q0, Body&& body) {
  std::ptrdiff_t c0 = 1 + py + pz, q = q0;
  for (int k = 0; k < mz; ++k, c0 += pz - py * my, q += lz - ly * my)
    for (int j = 0; j < my; ++j, c0 += py, q += ly) body(j, k, c0, q);
}

// The warm start's residual: four values stored, and their squares added to `sum` (in double).
inline __attribute__((always_inline)) void storeAndSquare(float* r, Float4 rc, Double4& sum) {
  store4f(r, rc);
  const Double4 rd{static_cast<double>(rc[0]), static_cast<double>(rc[1]), static_cast<double>(rc[2]),
                   static_cast<double>(rc[3])};  // (lane by lane: see TAKO_WIDEN4L)
  sum += rd * rd;
}

// group(c, sum) for c = 0, 4, 8, … < n8, the even groups into s0 and the odd into s1.
template <typename Group>
inline __attribute__((always_inline)) void inTwoChains(std::size_t n8, Double4& s0, Double4& s1, Group&& group) {
  for (std::size_t c = 0; c < n8; c += 8) {
    group(c, s0);
    group(c + 4, s1);
  }
}

inline double sumLanes(const Double4& s) { return (s[0] + s[1]) + (s[2] + s[3]); }

// The largest of four lanes of |value| bits, as a float.
inline float largest(const Bits4& b) {
  return std::bit_cast<float>(std::max(std::max(b[0], b[1]), std::max(b[2], b[3])));
}

}  // namespace

TAKO_FLUID_SIMD
double PressureSolver::negDivergenceNorm2(const MacVelocity& g, std::vector<float>& out) const {
  // out = −∇·u on the fluid cells (computeDivergence, negated) and |out|² in one pass.
  const double ihx = 1.0 / m_cellM.x(), ihy = 1.0 / m_cellM.y(), ihz = 1.0 / m_cellM.z();
  const int nx = m_nx, ny = m_ny, nz = m_nz;
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(m_sy), sz = static_cast<std::ptrdiff_t>(m_sz);
  const std::ptrdiff_t fy = g.sy, fz = g.sz;  // the field's lattice (shared by u, v, w)
  const float* const u = g.u.data();
  const float* const v = g.v.data();
  const float* const w = g.w.data();
  const float* const fluid = m_fluidF.data();
  const float fhx = static_cast<float>(ihx), fhy = static_cast<float>(ihy), fhz = static_cast<float>(ihz);
  float* const o = out.data();
  Double4 s[2] = {};
  // (The squares follow the rows in aligned groups of eight, from the group of the first
  // row's first cell to the group after the last row's last; see addSquaresUpTo.)
  std::ptrdiff_t sq = (1 + sy + sz) & ~std::ptrdiff_t{7}, end = sq;
  // (Rows that are whole blocks of eight take them eight at a time, unrolled whole at 16
  // cells; pointers advanced, not recomputed: the rows are short, and their set-up was
  // much of the pass. The same values as the four-lane loop.)
  const auto allRows = [&](auto row, auto width, auto rows, auto planes, auto rowStride, auto planeStride, auto fieldRow,
                        auto fieldPlane) __attribute__((always_inline)) {
    const int n = width;
    const std::ptrdiff_t ly = fieldRow, lz = fieldPlane;
    forEachRow(rows, planes, rowStride, planeStride, ly, lz, static_cast<std::ptrdiff_t>(g.slot(0, 0, 0)),
               [&](int, int, std::ptrdiff_t c0, std::ptrdiff_t q) __attribute__((always_inline)) {
                 zeroGap(o, end, c0);
                 row(u + q, v + q, v + q + ly, w + q, w + q + lz, fluid + c0, fhx, fhy, fhz, n, o + c0);
                 addSquaresUpTo(o, sq, end, s[0], s[1]);  // (up to the row before: its stores are done)
                 end = c0 + n;
               });
  };
  const auto by8 = [](auto... a) __attribute__((always_inline)) { negDivergenceRow8(a...); };
  const auto by4 = [](auto... a) __attribute__((always_inline)) { negDivergenceRowF(a...); };
  if (isGrid16(nx, ny, nz, sy, sz, fy, fz))
    allRows(by8, k16, k16, k16, kPaddedRow16, kPaddedPlane16, kFieldRow16, kFieldPlane16);
  else if (nx % 8 == 0)
    allRows(by8, nx, ny, nz, sy, sz, fy, fz);
  else
    allRows(by4, nx, ny, nz, sy, sz, fy, fz);
  // (A whole plane of ghosts follows the last row, so its group ends inside the vector.)
  const std::ptrdiff_t last = (end + 7) & ~std::ptrdiff_t{7};
  zeroGap(o, end, last);
  addSquaresUpTo(o, sq, last, s[0], s[1]);
  return sumLanes(s[0] + s[1]);
}

double PressureSolver::warmStartResidual(const Vec3& amount) {
  // The warm start where A φ is not known (the first step, or the operator changed):
  // φ += Σ_c amount_c·φ_c, A φ afresh, r = b − A φ, and |r|² (dot).
  addInflowResponse(amount);
  applyA(m_phi, m_t);
  m_tValid = true;
  double s = 0.0;
  for (std::size_t c = 0; c < m_r.size(); ++c) {
    m_r[c] = static_cast<float>(static_cast<double>(m_rhs[c]) - m_t[c]);
    s += static_cast<double>(m_r[c]) * static_cast<double>(m_r[c]);
  }
  return s;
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
  const float* rhsOld = m_rhs.data();
  const float* rhs = m_rhsNext.data();
  float* r = m_r.data();
  const std::size_t n = m_phi.size(), n8 = n - n % 8;
  // (Two chains of additions for the norm, the even and the odd groups of four: one chain
  // waited on its own latency.)
  Double4 s0{}, s1{};
  // Why (round fluid9): on grids whose vectors do not fit the cache (from 2¹⁶ cells, 40³),
  // the history projection's dots X_iᵀ r (solveCorrection) are taken here, while r is in
  // registers, instead of in a pass of their own that reads r again: a vector's worth of
  // memory traffic less (64³ flat-field and hill 1–2 % faster in the best of three
  // alternating runs, within the busy machine's noise). At 16³ everything is in
  // the L2 and the loop's instructions decide: there the four-lane dots cost more than
  // the eight-lane pass (100.8 against 104.9 µs a step), so that pass stays.
  constexpr std::size_t H = static_cast<std::size_t>(kHistory);
  const bool takeDots = n >= m_fusedDotsFromCells;
  std::array<const float*, H> hx{};
  for (std::size_t i = 0; i < H; ++i) hx[i] = m_histX[i].data();
  std::array<Float4, H> xr4{};
  const auto dots = [&](std::size_t c, Float4 rc) __attribute__((always_inline)) {
    for (std::size_t i = 0; i < H; ++i) xr4[i] += load4f(hx[i] + c) * rc;
  };
  std::array<float, H> xrTail{};
  // (In single precision like the vectors: b, b_old and r are each rounded to 6e-8 of
  // themselves, and r = b − (b_old − r_old) is a difference of close numbers, exact or
  // nearly; φ stays double, its inflow response added in double.)
  if (!basis) {
    inTwoChains(n8, s0, s1, [&](std::size_t c, Double4& sum) __attribute__((always_inline)) {
      const Float4 rc = load4f(rhs + c) - (load4f(rhsOld + c) - load4f(r + c));
      storeAndSquare(r + c, rc, sum);
      if (takeDots) dots(c, rc);
    });
    for (std::size_t c = n8; c < n; ++c) {
      r[c] = rhs[c] - (rhsOld[c] - r[c]);
      s0[0] += static_cast<double>(r[c]) * static_cast<double>(r[c]);
      if (takeDots)
        for (std::size_t i = 0; i < H; ++i) xrTail[i] += hx[i][c] * r[c];
    }
  } else {
    const double a0 = amount.x(), a1 = amount.y(), a2 = amount.z();
    const float f0 = static_cast<float>(a0), f1 = static_cast<float>(a1), f2 = static_cast<float>(a2);
    const float* b0 = m_basisPhi[0].data();
    const float* b1 = m_basisPhi[1].data();
    const float* b2 = m_basisPhi[2].data();
    const float* t0 = m_basisA[0].data();
    const float* t1 = m_basisA[1].data();
    const float* t2 = m_basisA[2].data();
    double* phi = m_phi.data();
    inTwoChains(n8, s0, s1, [&](std::size_t c, Double4& sum) __attribute__((always_inline)) {
      at4(phi + c) += (a0 * TAKO_WIDEN4L(b0 + c) + a1 * TAKO_WIDEN4L(b1 + c)) + a2 * TAKO_WIDEN4L(b2 + c);
      const Float4 tc = (load4f(rhsOld + c) - load4f(r + c)) + ((f0 * load4f(t0 + c) + f1 * load4f(t1 + c)) + f2 * load4f(t2 + c));
      const Float4 rc = load4f(rhs + c) - tc;
      storeAndSquare(r + c, rc, sum);
      if (takeDots) dots(c, rc);
    });
    const auto d = [](float x) { return static_cast<double>(x); };
    for (std::size_t c = n8; c < n; ++c) {
      phi[c] += (a0 * d(b0[c]) + a1 * d(b1[c])) + a2 * d(b2[c]);
      const float tc = (rhsOld[c] - r[c]) + ((f0 * t0[c] + f1 * t1[c]) + f2 * t2[c]);
      r[c] = rhs[c] - tc;
      s0[0] += d(r[c]) * d(r[c]);
      if (takeDots)
        for (std::size_t i = 0; i < H; ++i) xrTail[i] += hx[i][c] * r[c];
    }
  }
  for (std::size_t i = 0; i < H; ++i)
    m_histXr[i] = static_cast<double>(((xr4[i][0] + xr4[i][1]) + (xr4[i][2] + xr4[i][3])) + xrTail[i]);
  m_histXrFresh = takeDots;
  m_rhs.swap(m_rhsNext);
  rNorm2 = sumLanes(s0 + s1);
  return bNorm2;
}

TAKO_FLUID_SIMD
double PressureSolver::gradientAndResidual(MacVelocity& vel, double* p, const float* add) {
  // Why: u ← u − ∇p on the faces where the gradient acts (the masks; a ghost's p = 0 is
  // the outflow's ambient pressure), in single precision with p's differences taken in
  // double, and the fresh measurement of what divergence is left (computeDivergence's,
  // in float), in one sweep over the cell rows: row (j, k) moves its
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
  const std::ptrdiff_t fy = vel.sy, fz = vel.sz;  // the field's lattice (shared by u, v, w)
  float* const u = vel.u.data();
  float* const v = vel.v.data();
  float* const w = vel.w.data();
  const float* const gu = m_uGradF.data();
  const float* const gv = m_vGradF.data();
  const float* const gw = m_wGradF.data();
  const float* const fluid = m_fluidF.data();
  const float fhx = static_cast<float>(ihx), fhy = static_cast<float>(ihy), fhz = static_cast<float>(ihz);
  float* const r = m_r.data();
  // Why (fluid6a): with `add` (the inner CG's correction e), p += e is done here, a row
  // at a time just before a row first reads it (plane 0 first, then each row's plane-ahead
  // row as the row is reached; the other rows it reads are in its own plane, done
  // already), instead of in a pass of its own over φ. The same sums, bit for bit.
  const auto addRow = [p, add, nx](std::ptrdiff_t c0) __attribute__((always_inline)) {
    double* __restrict pr = p + c0;
    const float* __restrict er = add + c0;
    int i = 0;
    for (; i + 4 <= nx; i += 4) at4(pr + i) = Double4(at4(pr + i)) + TAKO_WIDEN4L(er + i);
    for (; i < nx; ++i) pr[i] += static_cast<double>(er[i]);
  };
  if (add != nullptr)
    for (int j = 0; j < ny; ++j) addRow(1 + sy * (j + 1) + sz);
  Bits4 bigU{}, bigV{}, bigW{};
  Double4 s[2] = {};
  std::ptrdiff_t sq = (1 + sy + sz) & ~std::ptrdiff_t{7}, end = sq;  // (as in negDivergenceNorm2)
  // Why (fluid9): rows that are whole blocks of four cells (16, 24, 32, 64, 128: the
  // benchmark's and the environments' sizes) take a block's x-, upper y- and upper z-faces
  // together and its divergence at once from the moved values still in registers (the
  // faces one to the right by a shuffle of this block and the next; the row's last x-face,
  // i = nx, on its own), each block's pressures loaded once (and p += e added to the
  // plane-ahead row's as they are read), instead of five row loops and a sixth re-reading
  // what they stored. The 16³ grid (the paper's) gets its sizes and strides as constants,
  // so the block loop is unrolled whole and every offset is an immediate: the pointers
  // then fit the registers. The same operations on every face and cell as the general
  // loops below, so the same values bit for bit.
  const auto rows4 = [&](auto width, auto rows, auto planes, auto rowStride, auto planeStride, auto fieldRow,
                         auto fieldPlane) __attribute__((always_inline)) {
    const int n = width, mz = planes;
    const std::ptrdiff_t py = rowStride, pz = planeStride, ly = fieldRow, lz = fieldPlane;
    forEachRow(rows, planes, py, pz, ly, lz, static_cast<std::ptrdiff_t>(vel.slot(0, 0, 0)),
               [&](int j, int k, std::ptrdiff_t c0, std::ptrdiff_t q) __attribute__((always_inline)) {
        double* const pc = p + c0;
        // (p += e for the plane-ahead row is done in the loop below, as its quads are read.)
        const float* const ez = add != nullptr && k + 1 < mz ? add + c0 + pz : nullptr;
        if (j == 0) moveFacesF(v + q, gv + q, pc, py, fhy, n, bigV);
        if (k == 0) moveFacesF(w + q, gw + q, pc, pz, fhz, n, bigW);
        float* const uq = u + q;
        const float* const guq = gu + q;
        float* const vq = v + q + ly;
        const float* const gvq = gv + q + ly;
        float* const wq = w + q + lz;
        const float* const gwq = gw + q + lz;
        const float* const vl = v + q;
        const float* const wl = w + q;
        const float* const fl = fluid + c0;
        float* const rr = r + c0;
        zeroGap(r, end, c0);
        Double4 pcur = at4(pc);
        Float4 uc = moved4(uq, guq, pcur - Double4(at4(pc - 1)), fhx);
        store4f(uq, uc);
        keepLargest(bigU, uc);
#pragma GCC unroll 4
        for (int i = 0; i < n; i += 4) {
          Float4 un;  // the faces i + 4 … i + 7, or the row's last face (i = n) in lane 0
          Double4 pnext{};
          if (i + 4 < n) {
            pnext = at4(pc + i + 4);
            un = moved4(uq + i + 4, guq + i + 4, pnext - Double4(at4(pc + i + 3)), fhx);
            store4f(uq + i + 4, un);
            keepLargest(bigU, un);
          } else {
            const float last = uq[n] - (guq[n] * static_cast<float>(pc[n] - pc[n - 1])) * fhx;
            uq[n] = last;
            bigU[0] = std::max(bigU[0], std::bit_cast<std::uint32_t>(last) & 0x7fffffffu);
            un = Float4{last, 0.0f, 0.0f, 0.0f};
          }
          Double4 pzq = at4(pc + pz + i);
          if (ez != nullptr) {
            pzq += TAKO_WIDEN4L(ez + i);
            at4(pc + pz + i) = pzq;
          }
          const Float4 vn = moved4(vq + i, gvq + i, Double4(at4(pc + py + i)) - pcur, fhy);
          store4f(vq + i, vn);
          keepLargest(bigV, vn);
          const Float4 wn = moved4(wq + i, gwq + i, pzq - pcur, fhz);
          store4f(wq + i, wn);
          keepLargest(bigW, wn);
          const Float4 du = __builtin_shufflevector(uc, un, 1, 2, 3, 4) - uc;
          const Float4 dv = vn - load4f(vl + i);
          const Float4 dw = wn - load4f(wl + i);
          store4f(rr + i, -(load4f(fl + i) * ((du * fhx + dv * fhy) + dw * fhz)));
          uc = un;
          pcur = pnext;
        }
        addSquaresUpTo(r, sq, end, s[0], s[1]);  // (up to the row before: its stores are done)
        end = c0 + n;
      });
  };
  if (isGrid16(nx, ny, nz, sy, sz, fy, fz))
    rows4(k16, k16, k16, kPaddedRow16, kPaddedPlane16, kFieldRow16, kFieldPlane16);
  else if (nx % 4 == 0)
    rows4(nx, ny, nz, sy, sz, fy, fz);
  else {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t c0 = 1 + sy * (j + 1) + sz * (k + 1);  // padded(0, j, k)
        const std::ptrdiff_t q = static_cast<std::ptrdiff_t>(vel.slot(0, j, k));
        if (add != nullptr && k + 1 < nz) addRow(c0 + sz);
        // The row's lower y-faces (j = 0 only) and lower z-faces (k = 0 only), then its
        // x-faces, upper y-faces (row j + 1) and upper z-faces (plane k + 1).
        if (j == 0) moveFacesF(v + q, gv + q, p + c0, sy, fhy, nx, bigV);
        if (k == 0) moveFacesF(w + q, gw + q, p + c0, sz, fhz, nx, bigW);
        moveFacesF(u + q, gu + q, p + c0, 1, fhx, nx + 1, bigU);
        moveFacesF(v + q + fy, gv + q + fy, p + c0 + sy, sy, fhy, nx, bigV);
        moveFacesF(w + q + fz, gw + q + fz, p + c0 + sz, sz, fhz, nx, bigW);
        zeroGap(r, end, c0);
        negDivergenceRowF(u + q, v + q, v + q + fy, w + q, w + q + fz, fluid + c0, fhx, fhy, fhz, nx, r + c0);
        addSquaresUpTo(r, sq, end, s[0], s[1]);  // (up to the row before: its stores are done)
        end = c0 + nx;
      }
  }
  const std::ptrdiff_t last = (end + 7) & ~std::ptrdiff_t{7};
  zeroGap(r, end, last);
  addSquaresUpTo(r, sq, last, s[0], s[1]);
  // The ghost slots for the next advection, and the largest speeds for its Courant test.
  // (The faces this pass does not move are the prescribed and closed ones, set by the
  // boundary pass; the masks are 0 there, so they went through moveFacesF unchanged and
  // are in the maxima too.)
  const std::array<double, 3> biggest{static_cast<double>(largest(bigU)), static_cast<double>(largest(bigV)),
                                      static_cast<double>(largest(bigW))};
  if (m_ghosts != nullptr) {
    vel.fillGhosts();
    m_ghosts->maxAbsMps = biggest;
  }
  // Why: the field is single precision, so each face value carries a rounding error of
  // up to half a unit in its last place, 2⁻²⁴·|u|, spread evenly: RMS ≤ 2⁻²³·|u|/√12.
  // A cell's divergence sums two faces per axis, each over h, so the rounding alone
  // leaves an RMS divergence of about 2⁻²³/√12 · √(2 Σ_c (max|u_c| / h_c)²) (bounded with
  // each component's largest value). No solve can measure less than that (project()
  // stops when its rounds stall there; docs/wind.md, "The single-precision floor"); in
  // any wind with gusts, advection leaves a divergence thousands of times larger.
  const double ux = biggest[0] * ihx, vy = biggest[1] * ihy, wz = biggest[2] * ihz;
  constexpr double kRoundingRms = 0x1p-23 / 3.4641016151377544;  // 2⁻²³/√12
  m_floor2 = kRoundingRms * kRoundingRms * 2.0 * ((ux * ux + vy * vy) + wz * wz) * static_cast<double>(m_fluidCount);
  return sumLanes(s[0] + s[1]);
}

}  // namespace tako::fluid
