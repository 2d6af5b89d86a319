#include "tako/fluid/WindField.h"

#include "Advection.h"
#include "PressureSolver.h"
#include "Simd.h"
#include "tako/core/Profile.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace tako::fluid {

namespace {

// Why: the same clamped trilinear lookup as MacVelocity's, inlined into the
// advection loops in lattice coordinates (no world-space conversion per sample).
inline double sampleLattice(const float* f, std::ptrdiff_t dj, std::ptrdiff_t dk, int sx, int sy, int sz, double gx, double gy,
                            double gz) {
  gx = std::min(std::max(gx, 0.0), static_cast<double>(sx - 1));
  gy = std::min(std::max(gy, 0.0), static_cast<double>(sy - 1));
  gz = std::min(std::max(gz, 0.0), static_cast<double>(sz - 1));
  const int i = std::min(static_cast<int>(gx), sx - 2);
  const int j = std::min(static_cast<int>(gy), sy - 2);
  const int k = std::min(static_cast<int>(gz), sz - 2);
  const double fx = gx - i, fy = gy - j, fz = gz - k;
  const float* q = f + i + dj * j + dk * k;
  const auto p = [q](std::ptrdiff_t o) { return static_cast<double>(q[o]); };
  const double c00 = p(0) + fx * (p(1) - p(0));
  const double c10 = p(dj) + fx * (p(dj + 1) - p(dj));
  const double c01 = p(dk) + fx * (p(dk + 1) - p(dk));
  const double c11 = p(dk + dj) + fx * (p(dk + dj + 1) - p(dk + dj));
  const double c0 = c00 + fy * (c10 - c00);
  const double c1 = c01 + fy * (c11 - c01);
  return c0 + fz * (c1 - c0);
}

// Why: when the air moves less than one cell per step (the usual case: 6 m/s, 10 ms
// and cells of metres give a Courant number of a few hundredths) the departure
// point lies between a face and its neighbours on each axis, so the trilinear
// lookup needs no floor or coordinate clamp: only the side of each neighbour and
// the displacement's size. Clamping the neighbour index at the lattice's edge is
// the same as clamping the coordinate. advectRunOf (below) is that lookup, and
// tests/fluid/AdvectionKernelTest.cpp checks it against a face-by-face version.

}  // namespace

namespace {

// Why: advection runs in single precision on the field's own ghost-padded lattice
// (MacVelocity): eight values fit one AVX2 register, and the ghosts, which repeat the
// nearest face, make the clamped lookup a plain load. All three components share the
// lattice (strides 1, sy, sz), so a face's neighbours in every component sit at fixed
// offsets and one loop can run over a whole plane, ghost columns included (their
// results land in the next field's ghost slots, which the projection fills again),
// instead of many short rows (WindField::Lattice).

// The largest |value| of one component's faces (sx × sy × sz at f0 = slot (0, 0, 0), rows
// dj and planes dk apart), for the Courant test: on the floats' bit patterns with the sign
// cleared (for finite floats their order is the integers' order, and an integer maximum
// vectorises where a floating-point one (NaN rules) does not).
TAKO_FLUID_SIMD
double largestFace(const float* f0, int sx, int sy, int sz, std::ptrdiff_t dj, std::ptrdiff_t dk) {
  std::uint32_t biggest = 0;
  for (int k = 0; k < sz; ++k)
    for (int j = 0; j < sy; ++j) {
      const float* row = f0 + dj * j + dk * k;
      for (int i = 0; i < sx; ++i) biggest = std::max(biggest, std::bit_cast<std::uint32_t>(row[i]) & 0x7fffffffu);
    }
  return static_cast<double>(std::bit_cast<float>(biggest));
}

// Eight floats as a value (register), and read in place at any float address (the type
// may alias float and needs only float alignment). Vectors of 32 bytes never cross a
// function boundary by value (lambdas take and give them by reference): without AVX
// that would change the ABI between the two clones.
using Float8 = float __attribute__((vector_size(32)));
using Float8Ref = float __attribute__((vector_size(32), aligned(4), may_alias));
using Int8 = std::int32_t __attribute__((vector_size(32)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
inline const Float8Ref& at8(const float* p) { return *reinterpret_cast<const Float8Ref*>(p); }
// Every lambda of a kernel is inlined into it (else it would be compiled for the
// baseline target, outside the clone).
#define TAKO_INLINE __attribute__((always_inline))
#define TAKO_BROADCAST8(x) (Float8{(x), (x), (x), (x), (x), (x), (x), (x)})

// Why: the Courant ≤ 1 semi-Lagrangian lookup (see the Why after sampleLattice) for `runs` runs of n ≥ 8
// consecutive lattice positions, the first from `first`, each one lattice row (sy) after
// the one before, eight at a time (the last eight overlap the previous
// block when n is not a multiple of eight: they are recomputed to the same values). `c`
// is the component advected (0 = u, 1 = v, 2 = w); the velocity at its face is its own
// value along its axis and the average of the four nearest faces of each other component
// (the same stencil as advect()). Each block first finds whether all its lanes have the
// same upwind side along x and along z (one AND across the lanes of the sign bits and
// their complements), then runs the lookup compiled for that case: along the wind and
// across it horizontally they nearly always agree (2 loads instead of 3 per axis), and
// vertically about half the time, so the y rows are always picked lane by lane.
template <int c>
TAKO_FLUID_SIMD void advectRunOf(const float* __restrict U, const float* __restrict V, const float* __restrict W, std::ptrdiff_t sy,
                        std::ptrdiff_t sz, float tx, float ty, float tz, std::ptrdiff_t first, std::ptrdiff_t n,
                        int runs, float* __restrict out) {
  assert(n >= 8);
  const float* F = c == 0 ? U : c == 1 ? V : W;
  // Offsets of the four faces of the other components around a face of component c:
  // {−e_c, 0} × {0, +e_a}, e the lattice step along an axis.
  const std::ptrdiff_t back = c == 0 ? 1 : c == 1 ? sy : sz;
  const Float8 quarter = TAKO_BROADCAST8(0.25f), ntx = TAKO_BROADCAST8(-tx), nty = TAKO_BROADCAST8(-ty), ntz = TAKO_BROADCAST8(-tz);
  const Float8 zero = TAKO_BROADCAST8(0.0f);
  const Int8 magnitude = {0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff};
  const auto avg = [&](const float* A, std::ptrdiff_t t, std::ptrdiff_t across, Float8& r) TAKO_INLINE {
    r = quarter * (((at8(A + t - back) + at8(A + t)) + at8(A + t - back + across)) + at8(A + t + across));
  };
  // The lookup for the eight lanes at p (a pointer into F), into r. The upwind neighbour
  // along an axis is, per lane, −step or +step; when all eight lanes agree (sideX or sideZ
  // −1 or +1, known at compile time) it is one load, otherwise (0) both candidates are
  // loaded and each lane's picked. A pick commutes with the arithmetic, so either way
  // the eight corners and the seven interpolations are the same values in the same
  // order as the face-by-face lookup's.
  const float* p = F;
  Int8 xm{}, ym{}, zm{};
  Float8 wx{}, wy{}, wz{};
  const auto upwindTrilinear = [&](auto sideX, auto sideZ, Float8& r) TAKO_INLINE {
    const auto at = [&](std::ptrdiff_t o, Float8& v) TAKO_INLINE { v = at8(p + o); };
    const auto X = [&](auto f, std::ptrdiff_t o, Float8& v) TAKO_INLINE {
      if constexpr (decltype(sideX)::value == 0) {
        Float8 lo, hi;
        f(o - 1, lo);
        f(o + 1, hi);
        v = xm ? lo : hi;
      } else {
        f(o + decltype(sideX)::value, v);
      }
    };
    const auto Y = [&](auto f, std::ptrdiff_t o, Float8& v) TAKO_INLINE {
      Float8 lo, hi;
      f(o - sy, lo);
      f(o + sy, hi);
      v = ym ? lo : hi;
    };
    const auto Z = [&](auto f, std::ptrdiff_t o, Float8& v) TAKO_INLINE {
      if constexpr (decltype(sideZ)::value == 0) {
        Float8 lo, hi;
        f(o - sz, lo);
        f(o + sz, hi);
        v = zm ? lo : hi;
      } else {
        f(o + decltype(sideZ)::value * sz, v);
      }
    };
    const auto xAt = [&](std::ptrdiff_t o, Float8& v) TAKO_INLINE { X(at, o, v); };
    const auto yAt = [&](std::ptrdiff_t o, Float8& v) TAKO_INLINE { Y(at, o, v); };
    const auto yxAt = [&](std::ptrdiff_t o, Float8& v) TAKO_INLINE { Y(xAt, o, v); };
    // Corners c<x><y><z>: 1 = the upwind neighbour along that axis.
    Float8 c000, c100, c010, c110, c001, c101, c011, c111;
    at(0, c000);
    xAt(0, c100);
    yAt(0, c010);
    yxAt(0, c110);
    Z(at, 0, c001);
    Z(xAt, 0, c101);
    Z(yAt, 0, c011);
    Z(yxAt, 0, c111);
    const Float8 e00 = c000 + wx * (c100 - c000);
    const Float8 c10 = c010 + wx * (c110 - c010);
    const Float8 c01 = c001 + wx * (c101 - c001);
    const Float8 c11 = c011 + wx * (c111 - c011);
    const Float8 c0 = e00 + wy * (c10 - e00);
    const Float8 c1 = c01 + wy * (c11 - c01);
    r = c0 + wz * (c1 - c0);
  };
  for (int run = 0; run < runs; ++run, first += sy)
  for (std::ptrdiff_t b = 0; b < n; b += 8) {
    const std::ptrdiff_t t = first + std::min(b, n - 8);
    Float8 vx, vy, vz;
    if constexpr (c == 0) vx = at8(U + t);
    else avg(U, t, 1, vx);
    if constexpr (c == 1) vy = at8(V + t);
    else avg(V, t, sy, vy);
    if constexpr (c == 2) vz = at8(W + t);
    else avg(W, t, sz, vz);
    const Float8 dx = ntx * vx, dy = nty * vy, dz = ntz * vz;
    wx = __builtin_bit_cast(Float8, __builtin_bit_cast(Int8, dx) & magnitude);
    wy = __builtin_bit_cast(Float8, __builtin_bit_cast(Int8, dy) & magnitude);
    wz = __builtin_bit_cast(Float8, __builtin_bit_cast(Int8, dz) & magnitude);
    xm = dx < zero;
    ym = dy < zero;
    zm = dz < zero;
    // Bits 0–1: the lane's upwind side is −1 along x, z; bits 2–3: it is +1.
    const Int8 sides = (xm & 1) | (zm & 2);
    const Int8 both = sides | ((sides ^ 3) << 2);
    Int4 low, high;
    std::memcpy(&low, &both, sizeof low);
    std::memcpy(&high, reinterpret_cast<const char*>(&both) + sizeof low, sizeof high);
    Int4 all = low & high;
    all &= __builtin_shufflevector(all, all, 2, 3, 0, 1);
    all &= __builtin_shufflevector(all, all, 1, 0, 3, 2);
    const int allNegative = all[0] & 3, allPositive = (all[0] >> 2) & 3;
    p = F + t;
    // Branches, not a computed offset: the lookup's loads need not wait for the AND
    // across lanes (the branch is predicted: the upwind side along x and z is that of
    // the mean wind and the blocks before it).
    using Neg = std::integral_constant<int, -1>;
    using Both = std::integral_constant<int, 0>;
    using Pos = std::integral_constant<int, 1>;
    const auto alongZ = [&](auto sideX, Float8& v) TAKO_INLINE {
      if ((allNegative & 2) != 0) upwindTrilinear(sideX, Neg{}, v);
      else if ((allPositive & 2) != 0) upwindTrilinear(sideX, Pos{}, v);
      else upwindTrilinear(sideX, Both{}, v);
    };
    Float8 r;
    if ((allNegative & 1) != 0) alongZ(Neg{}, r);
    else if ((allPositive & 1) != 0) alongZ(Pos{}, r);
    else upwindTrilinear(Both{}, Both{}, r);
    std::memcpy(out + t, &r, sizeof r);
  }
}

// Why: the boundary pass's faces as runs (WindField::FaceRun): a run of faces one apart
// is a vectorised loop instead of one indexed store per face. Each face gets
// factor × value (0 when there are no factors), as before.
TAKO_FLUID_SIMD
void setRunFaces(float* __restrict f, std::uint32_t start, std::uint32_t count, std::uint32_t stride,
                 const double* __restrict factors, double value) {
  float* dst = f + start;
  if (factors == nullptr) {
    if (stride == 1) std::fill_n(dst, count, 0.0f);
    else for (std::uint32_t q = 0; q < count; ++q) dst[static_cast<std::size_t>(q) * stride] = 0.0f;
  } else if (stride == 1) {
    for (std::uint32_t q = 0; q < count; ++q) dst[q] = static_cast<float>(factors[q] * value);
  } else {
    for (std::uint32_t q = 0; q < count; ++q) dst[static_cast<std::size_t>(q) * stride] = static_cast<float>(factors[q] * value);
  }
}

}  // namespace

// Why: one kernel per component, so each is straight-line code (see Advection.h).
void advectLatticeRuns(int c, const float* U, const float* V, const float* W, std::ptrdiff_t sy, std::ptrdiff_t sz, float tx,
                       float ty, float tz, std::ptrdiff_t first, std::ptrdiff_t n, int runs, float* out) {
  if (c == 0) advectRunOf<0>(U, V, W, sy, sz, tx, ty, tz, first, n, runs, out);
  else if (c == 1) advectRunOf<1>(U, V, W, sy, sz, tx, ty, tz, first, n, runs, out);
  else advectRunOf<2>(U, V, W, sy, sz, tx, ty, tz, first, n, runs, out);
}

// Why: the inner faces of one run, four at a time: the divisions (two per face) were most
// of the boundary pass, and four-lane divisions cost little more than one. Each face is
// (n_outer − sign·h·((a1 − a0)/h_a + (b1 − b0)/h_b))·keep, the same operations in the same
// order as one at a time. No face of a run is read by another face of the same run (inner
// faces are normal to the plane, the faces read are its outer and tangential faces).
TAKO_FLUID_SIMD
void WindField::innerFacesRun(float* n, const float* a, const float* b, double ha, double hb, const InnerRun& run) {
  using Double4 = double __attribute__((vector_size(32)));
  const std::size_t count = run.inner.size();
  const std::uint32_t* in = run.inner.data();
  const std::uint32_t* out = run.outer.data();
  const std::uint32_t* a0 = run.a0.data();
  const std::uint32_t* a1 = run.a1.data();
  const std::uint32_t* b0 = run.b0.data();
  const std::uint32_t* b1 = run.b1.data();
  const double* signH = run.signH.data();
  const double* keep = run.keep.data();
  std::size_t q = 0;
  for (; q + 4 <= count; q += 4) {
    const auto A = [a](std::uint32_t x) { return static_cast<double>(a[x]); };
    const auto B = [b](std::uint32_t x) { return static_cast<double>(b[x]); };
    const auto N = [n](std::uint32_t x) { return static_cast<double>(n[x]); };
    const Double4 da{A(a1[q]) - A(a0[q]), A(a1[q + 1]) - A(a0[q + 1]), A(a1[q + 2]) - A(a0[q + 2]), A(a1[q + 3]) - A(a0[q + 3])};
    const Double4 db{B(b1[q]) - B(b0[q]), B(b1[q + 1]) - B(b0[q + 1]), B(b1[q + 2]) - B(b0[q + 2]), B(b1[q + 3]) - B(b0[q + 3])};
    const Double4 outer{N(out[q]), N(out[q + 1]), N(out[q + 2]), N(out[q + 3])};
    Double4 sh, kp;
    std::memcpy(&sh, signH + q, sizeof sh);
    std::memcpy(&kp, keep + q, sizeof kp);
    const Double4 tangential = da / ha + db / hb;
    const Double4 value = (outer - sh * tangential) * kp;
    for (std::size_t l = 0; l < 4; ++l) n[in[q + l]] = static_cast<float>(value[l]);
  }
  const auto d = [](float x) { return static_cast<double>(x); };
  for (; q < count; ++q) {
    const double tangential = (d(a[a1[q]]) - d(a[a0[q]])) / ha + (d(b[b1[q]]) - d(b[b0[q]])) / hb;
    n[in[q]] = static_cast<float>((d(n[out[q]]) - signH[q] * tangential) * keep[q]);
  }
}

WindField::WindField(const EnvironmentDef& def, Heightfield terrain, const Rng& rng, double lineLengthM)
    : m_def(def), m_terrain(std::move(terrain)), m_ghosts(std::make_unique<GhostedField>()),
      m_pressure(std::make_unique<PressureSolver>()),
      m_gusts(def.wind, rng), m_speedMps(def.wind.speedMps), m_directionDeg(def.wind.directionDeg) {
  assert(def.solver.cells >= 4 && def.solver.cells <= 128);
  m_domain = resolveDomain(m_def, m_terrain, lineLengthM);
  buildGeometry();
  classifySides();
  // Start from the mean log-law profile over the local ground everywhere, then make it
  // divergence-free with a tight solve, so the first steps do not carry a start-up transient.
  const Vec3 d = windDirection(m_directionDeg);
  const auto fill = [&](std::vector<float>& f, int axis, int sx, int sy, int sz) {
    for (int k = 0; k < sz; ++k)
      for (int j = 0; j < sy; ++j)
        for (int i = 0; i < sx; ++i) {
          const Vec3 p = m_vel.facePosition(axis, i, j, k);
          const double h = p.y() - m_terrain.heightAt(p.x(), p.z());
          f[m_vel.slot(i, j, k)] =
              static_cast<float>(m_speedMps * logLawFactor(h, m_def.wind.referenceHeightM, m_def.wind.roughnessLengthM) * d[axis]);
        }
  };
  fill(m_vel.u, 0, m_vel.nx + 1, m_vel.ny, m_vel.nz);
  fill(m_vel.v, 1, m_vel.nx, m_vel.ny + 1, m_vel.nz);
  fill(m_vel.w, 2, m_vel.nx, m_vel.ny, m_vel.nz + 1);
  applyBoundaries();
  m_stats = projectAndCopy(1e-8, 10000, Vec3::Zero());
  m_lastInflowMps = m_inflowMps;
}

WindField::WindField(WindField&&) noexcept = default;
WindField& WindField::operator=(WindField&&) noexcept = default;
WindField::~WindField() = default;

void WindField::buildGeometry() {
  const int n = static_cast<int>(m_def.solver.cells);
  m_vel.resize(n, n, n);
  m_vel.originM = m_domain.originM;
  m_vel.cellM = m_domain.sizeM / static_cast<double>(n);
  m_next = m_vel;
  const int nx = n, ny = n, nz = n;
  m_lattice.px = nx + 3;
  m_lattice.py = ny + 3;
  m_lattice.pz = nz + 3;
  m_lattice.sy = m_vel.sy;
  m_lattice.sz = m_vel.sz;
  // Why: a cell is terrain when its centre is below the ground there (the paper's
  // solid cells, §4.1); the heightfield is the same one physics collides with.
  m_solid.assign(static_cast<std::size_t>(nx * ny * nz), 0);
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const Vec3 c = m_vel.facePosition(1, i, 0, k);
      const double ground = m_terrain.heightAt(c.x(), c.z());
      for (int j = 0; j < ny; ++j) {
        const double y = m_vel.originM.y() + (j + 0.5) * m_vel.cellM.y();
        if (y < ground) m_solid[static_cast<std::size_t>(i + nx * (j + ny * k))] = 1;
      }
    }

  // Faces touching a solid cell carry no flow; the ground and lid faces carry no vertical flow.
  const auto solidAt = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
    return m_solid[static_cast<std::size_t>(i + nx * (j + ny * k))] != 0;
  };
  m_uKeep.assign(m_vel.u.size(), 1.0);
  m_vKeep.assign(m_vel.v.size(), 1.0);
  m_wKeep.assign(m_vel.w.size(), 1.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i)
        if (solidAt(i - 1, j, k) || solidAt(i, j, k)) m_uKeep[m_vel.uIndex(i, j, k)] = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (j == 0 || j == ny || solidAt(i, j - 1, k) || solidAt(i, j, k)) m_vKeep[m_vel.vIndex(i, j, k)] = 0.0;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (solidAt(i, j, k - 1) || solidAt(i, j, k)) m_wKeep[m_vel.wIndex(i, j, k)] = 0.0;

  const std::array<const std::vector<double>*, 3> keeps{&m_uKeep, &m_vKeep, &m_wKeep};
  for (std::size_t c = 0; c < 3; ++c) {
    m_closedFaces[c].clear();
    for (std::size_t q = 0; q < keeps[c]->size(); ++q)
      if ((*keeps[c])[q] == 0.0) m_closedFaces[c].push_back(static_cast<std::uint32_t>(q));
    m_closedRuns[c] = faceRuns(m_closedFaces[c]);
  }

  // The inflow "plane" of each side (the paper forces the wind on a plane of grid
  // points): its normal faces, plus the tangential faces of the first cell layer so
  // the incoming air carries the full inflow vector.
  const auto factorAt = [&](int axis, int i, int j, int k) {
    const Vec3 p = m_vel.facePosition(axis, i, j, k);
    return logLawFactor(p.y() - m_terrain.heightAt(p.x(), p.z()), m_def.wind.referenceHeightM, m_def.wind.roughnessLengthM);
  };
  for (auto& side : m_inflow)
    for (auto& list : side) list.clear();
  const auto add = [&](Side s, int axis, int i, int j, int k) {
    const std::size_t idx = axis == 0 ? m_vel.uIndex(i, j, k) : axis == 1 ? m_vel.vIndex(i, j, k) : m_vel.wIndex(i, j, k);
    m_inflow[static_cast<std::size_t>(s)][static_cast<std::size_t>(axis)].push_back(
        InflowFace{static_cast<std::uint32_t>(idx), factorAt(axis, i, j, k)});
  };
  for (int sideX = 0; sideX < 2; ++sideX) {
    const Side s = sideX == 0 ? Side::MinX : Side::MaxX;
    const int face = sideX == 0 ? 0 : nx, layer = sideX == 0 ? 0 : nx - 1;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        add(s, 0, face, j, k);
        if (j > 0) add(s, 1, layer, j, k);
        if (k > 0) add(s, 2, layer, j, k);
      }
  }
  for (int sideZ = 0; sideZ < 2; ++sideZ) {
    const Side s = sideZ == 0 ? Side::MinZ : Side::MaxZ;
    const int face = sideZ == 0 ? 0 : nz, layer = sideZ == 0 ? 0 : nz - 1;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        add(s, 2, i, j, face);
        if (i > 0) add(s, 0, i, j, layer);
        if (j > 0) add(s, 1, i, j, layer);
      }
  }
  for (std::size_t s = 0; s < 6; ++s)
    for (std::size_t axis = 0; axis < 3; ++axis) {
      std::vector<std::uint32_t> indices;
      m_inflowFactors[s][axis].clear();
      for (const InflowFace& face : m_inflow[s][axis]) {
        indices.push_back(face.index);
        m_inflowFactors[s][axis].push_back(face.factor);
      }
      m_inflowRuns[s][axis] = faceRuns(indices);
    }
}

std::vector<WindField::FaceRun> WindField::faceRuns(const std::vector<std::uint32_t>& indices) {
  // Greedy: each run extends while the next index is one stride on (the stride set by
  // the run's first two faces), so the runs hold the faces in list order.
  std::vector<FaceRun> runs;
  for (std::size_t q = 0; q < indices.size();) {
    FaceRun run;
    run.start = indices[q];
    run.from = static_cast<std::uint32_t>(q);
    run.count = 1;
    if (q + 1 < indices.size() && indices[q + 1] > indices[q]) {
      run.stride = indices[q + 1] - indices[q];
      while (q + run.count < indices.size() && indices[q + run.count] == indices[q + run.count - 1] + run.stride) ++run.count;
    }
    runs.push_back(run);
    q += run.count;
  }
  return runs;
}

void WindField::classifySides() {
  // Why: a side is open (outflow, p = 0) when the mean wind leaves through it;
  // every other side has its velocity prescribed (inflow, or a far-field wall for
  // sides parallel to the wind). The ground and the free-slip lid are closed.
  const Vec3 d = windDirection(m_directionDeg);
  constexpr double kParallel = 1e-9;
  std::array<bool, 6> out{};
  out[static_cast<std::size_t>(Side::MinX)] = -d.x() > kParallel;
  out[static_cast<std::size_t>(Side::MaxX)] = d.x() > kParallel;
  out[static_cast<std::size_t>(Side::MinZ)] = -d.z() > kParallel;
  out[static_cast<std::size_t>(Side::MaxZ)] = d.z() > kParallel;
  const bool changed = out != m_outflow || m_pressure->solidCells().empty();
  m_outflow = out;
  if (!changed) return;
  // Why: the inflow plane's faces are re-set every step, so they are boundary
  // conditions, not unknowns: the projection must not move them (if it did, the
  // next overwrite would undo its correction and re-create that divergence).
  buildInnerFaces();
  std::array<std::vector<std::uint8_t>, 3> prescribed{std::vector<std::uint8_t>(m_vel.u.size(), 0),
                                                      std::vector<std::uint8_t>(m_vel.v.size(), 0),
                                                      std::vector<std::uint8_t>(m_vel.w.size(), 0)};
  for (std::size_t s = 0; s < 6; ++s) {
    if (m_outflow[s]) continue;
    for (std::size_t c = 0; c < 3; ++c)
      for (const InflowFace& face : m_inflow[s][c]) prescribed[c][face.index] = 1;
  }
  for (const InnerFace& f : m_innerFaces) prescribed[f.axis][f.inner] = 1;
  // Why: a z-plane of a component whose every face the boundary pass overwrites (the
  // inflow planes and far-field walls on ±Z) need not be advected. Only without
  // diffusion, which reads the advected values before the boundary pass.
  // Likewise u's columns on the ±X sides that are prescribed (at least one always is: a
  // side is outflow only when the wind leaves through it): with them left out a row of u
  // is nx faces, whole blocks at 16, 24, 32, 64 cells.
  const bool diffusing = m_def.solver.viscosityM2ps > 0.0;
  m_uColumns[0] = !diffusing && !m_outflow[static_cast<std::size_t>(Side::MinX)] ? 1 : 0;
  m_uColumns[1] = m_vel.nx + 1 - m_uColumns[0] - (!diffusing && !m_outflow[static_cast<std::size_t>(Side::MaxX)] ? 1 : 0);
  const std::array<const std::vector<double>*, 3> keeps{&m_uKeep, &m_vKeep, &m_wKeep};
  for (std::size_t c = 0; c < 3; ++c) {
    const int sx = m_vel.nx + (c == 0 ? 1 : 0), sy = m_vel.ny + (c == 1 ? 1 : 0), planes = m_vel.nz + (c == 2 ? 1 : 0);
    m_skipPlane[c].assign(static_cast<std::size_t>(planes), 0);
    if (m_def.solver.viscosityM2ps > 0.0) continue;
    for (int k = 0; k < planes; ++k) {
      bool all = true;
      for (int j = 0; j < sy && all; ++j)
        for (int i = 0; i < sx && all; ++i) {
          const std::size_t q = m_vel.slot(i, j, k);
          all = prescribed[c][q] != 0 || (*keeps[c])[q] == 0.0;
        }
      m_skipPlane[c][static_cast<std::size_t>(k)] = all ? 1 : 0;
    }
  }
  m_pressure->configure(m_vel, m_solid, m_outflow, prescribed);
  // The inflow basis: the face values a unit inflow component puts on the domain.
  std::array<MacVelocity, 3> basis{m_vel, m_vel, m_vel};
  for (std::size_t c = 0; c < 3; ++c) {
    for (auto* f : {&basis[c].u, &basis[c].v, &basis[c].w}) std::fill(f->begin(), f->end(), 0.0f);
    Vec3 unit = Vec3::Zero();
    unit[static_cast<Eigen::Index>(c)] = 1.0;
    imposeInflow(basis[c], unit);
  }
  m_pressure->setInflowBasis(basis);
}

void WindField::buildInnerFaces() {
  // One inner face per cell of each inflow plane: ±X planes first, then ±Z planes
  // skipping the corner cells the ±X planes already closed.
  m_innerFaces.clear();
  const int nx = m_vel.nx, ny = m_vel.ny, nz = m_vel.nz;
  const auto isIn = [&](Side s) { return !m_outflow[static_cast<std::size_t>(s)]; };
  const auto u = [&](int i, int j, int k) { return static_cast<std::uint32_t>(m_vel.uIndex(i, j, k)); };
  const auto v = [&](int i, int j, int k) { return static_cast<std::uint32_t>(m_vel.vIndex(i, j, k)); };
  const auto w = [&](int i, int j, int k) { return static_cast<std::uint32_t>(m_vel.wIndex(i, j, k)); };
  for (int sideX = 0; sideX < 2; ++sideX) {
    if (!isIn(sideX == 0 ? Side::MinX : Side::MaxX)) continue;
    const int i = sideX == 0 ? 0 : nx - 1;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        InnerFace f;
        f.axis = 0;
        f.inner = sideX == 0 ? u(1, j, k) : u(nx - 1, j, k);
        f.outer = sideX == 0 ? u(0, j, k) : u(nx, j, k);
        f.sign = sideX == 0 ? 1.0 : -1.0;
        f.tangentAxis = {1, 2};
        f.tangent = {v(i, j, k), v(i, j + 1, k), w(i, j, k), w(i, j, k + 1)};
        f.keep = m_uKeep[f.inner];
        m_innerFaces.push_back(f);
      }
  }
  for (int sideZ = 0; sideZ < 2; ++sideZ) {
    if (!isIn(sideZ == 0 ? Side::MinZ : Side::MaxZ)) continue;
    const int k = sideZ == 0 ? 0 : nz - 1;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if ((i == 0 && isIn(Side::MinX)) || (i == nx - 1 && isIn(Side::MaxX))) continue;
        InnerFace f;
        f.axis = 2;
        f.inner = sideZ == 0 ? w(i, j, 1) : w(i, j, nz - 1);
        f.outer = sideZ == 0 ? w(i, j, 0) : w(i, j, nz);
        f.sign = sideZ == 0 ? 1.0 : -1.0;
        f.tangentAxis = {0, 1};
        f.tangent = {u(i, j, k), u(i + 1, j, k), v(i, j, k), v(i, j + 1, k)};
        f.keep = m_wKeep[f.inner];
        m_innerFaces.push_back(f);
      }
  }
  m_innerRuns.clear();
  const std::array<double, 3> h{m_vel.cellM.x(), m_vel.cellM.y(), m_vel.cellM.z()};
  for (const InnerFace& f : m_innerFaces) {
    if (m_innerRuns.empty() || m_innerRuns.back().axis != f.axis || m_innerRuns.back().tangentA != f.tangentAxis[0] ||
        m_innerRuns.back().tangentB != f.tangentAxis[1]) {
      m_innerRuns.emplace_back();
      m_innerRuns.back().axis = f.axis;
      m_innerRuns.back().tangentA = f.tangentAxis[0];
      m_innerRuns.back().tangentB = f.tangentAxis[1];
    }
    InnerRun& run = m_innerRuns.back();
    run.inner.push_back(f.inner);
    run.outer.push_back(f.outer);
    run.a0.push_back(f.tangent[0]);
    run.a1.push_back(f.tangent[1]);
    run.b0.push_back(f.tangent[2]);
    run.b1.push_back(f.tangent[3]);
    run.signH.push_back(f.sign * h[f.axis]);
    run.keep.push_back(f.keep);
  }
}

void WindField::setWind(double speedMps, double directionDeg) {
  assert(std::isfinite(speedMps) && std::isfinite(directionDeg));
  m_speedMps = std::max(0.0, speedMps);
  m_directionDeg = directionDeg;
  classifySides();
}

Vec3 WindField::inflowVelocity(double heightAboveGroundM) const {
  const Vec3 d = windDirection(m_directionDeg);
  const Vec3 cross(-d.z(), 0.0, d.x());
  const double u = m_speedMps * logLawFactor(heightAboveGroundM, m_def.wind.referenceHeightM, m_def.wind.roughnessLengthM);
  return u * (m_gusts.speedFactor() * d + m_gusts.crossFraction() * cross + m_gusts.verticalFraction() * worldUp());
}

void WindField::advect(double dtS) {
  // Semi-Lagrangian advection (Stam 1999, §2.3): each face value is the old field at
  // the point the air came from, x − dt·u(x), traced in lattice coordinates. The
  // velocity at a face uses the face's own component and the average of the four
  // nearest faces of each other component (clamped at the domain's edge).
  const int nx = m_vel.nx, ny = m_vel.ny, nz = m_vel.nz;
  const float* u = m_vel.u.data();
  const float* v = m_vel.v.data();
  const float* w = m_vel.w.data();
  const double tx = dtS / m_vel.cellM.x(), ty = dtS / m_vel.cellM.y(), tz = dtS / m_vel.cellM.z();
  // The ghost slots advectNear reads, and the largest speeds for its Courant test (both
  // left by the projection's last pass, or made here when the step before did not end in it).
  GhostedField& ghosts = *m_ghosts;
  const std::size_t o = m_vel.slot(0, 0, 0);
  const std::ptrdiff_t dj = m_vel.sy, dk = m_vel.sz;
  if (!ghosts.fresh) {
    m_vel.fillGhosts();
    ghosts.maxAbsMps = {largestFace(u + o, nx + 1, ny, nz, dj, dk), largestFace(v + o, nx, ny + 1, nz, dj, dk),
                        largestFace(w + o, nx, ny, nz + 1, dj, dk)};
  }
  ghosts.fresh = false;  // advection and the boundary pass change the field
  const double uMax = ghosts.maxAbsMps[0], vMax = ghosts.maxAbsMps[1], wMax = ghosts.maxAbsMps[2];
  if (uMax * tx <= 1.0 && vMax * ty <= 1.0 && wMax * tz <= 1.0) {
    advectNear(dtS);
    return;
  }
  const auto U = [&](int i, int j, int k) { return static_cast<double>(u[m_vel.slot(i, j, k)]); };
  const auto V = [&](int i, int j, int k) { return static_cast<double>(v[m_vel.slot(i, j, k)]); };
  const auto W = [&](int i, int j, int k) { return static_cast<double>(w[m_vel.slot(i, j, k)]); };

  float* un = m_next.u.data();
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int a = std::max(i - 1, 0), b = std::min(i, nx - 1);
        const double uu = U(i, j, k);
        const double vv = 0.25 * (V(a, j, k) + V(b, j, k) + V(a, j + 1, k) + V(b, j + 1, k));
        const double ww = 0.25 * (W(a, j, k) + W(b, j, k) + W(a, j, k + 1) + W(b, j, k + 1));
        un[m_vel.slot(i, j, k)] = static_cast<float>(sampleLattice(u + o, dj, dk, nx + 1, ny, nz, i - tx * uu, j - ty * vv, k - tz * ww));
      }
  float* vn = m_next.v.data();
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j) {
      const int a = std::max(j - 1, 0), b = std::min(j, ny - 1);
      for (int i = 0; i < nx; ++i) {
        const double uu = 0.25 * (U(i, a, k) + U(i + 1, a, k) + U(i, b, k) + U(i + 1, b, k));
        const double vv = V(i, j, k);
        const double ww = 0.25 * (W(i, a, k) + W(i, b, k) + W(i, a, k + 1) + W(i, b, k + 1));
        vn[m_vel.slot(i, j, k)] = static_cast<float>(sampleLattice(v + o, dj, dk, nx, ny + 1, nz, i - tx * uu, j - ty * vv, k - tz * ww));
      }
    }
  float* wn = m_next.w.data();
  for (int k = 0; k <= nz; ++k) {
    const int a = std::max(k - 1, 0), b = std::min(k, nz - 1);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double uu = 0.25 * (U(i, j, a) + U(i + 1, j, a) + U(i, j, b) + U(i + 1, j, b));
        const double vv = 0.25 * (V(i, j, a) + V(i, j + 1, a) + V(i, j, b) + V(i, j + 1, b));
        const double ww = W(i, j, k);
        wn[m_vel.slot(i, j, k)] = static_cast<float>(sampleLattice(w + o, dj, dk, nx, ny, nz + 1, i - tx * uu, j - ty * vv, k - tz * ww));
      }
  }
  std::swap(m_vel.u, m_next.u);
  std::swap(m_vel.v, m_next.v);
  std::swap(m_vel.w, m_next.w);
}


void WindField::advectNear(double dtS) {
  // The same semi-Lagrangian step as advect(), for Courant numbers ≤ 1 (see advectRunOf),
  // in single precision on the shared padded lattice (see WindField::Lattice).
  const int nx = m_vel.nx, ny = m_vel.ny, nz = m_vel.nz;
  const float tx = static_cast<float>(dtS / m_vel.cellM.x());
  const float ty = static_cast<float>(dtS / m_vel.cellM.y());
  const float tz = static_cast<float>(dtS / m_vel.cellM.z());
  const Lattice& L = m_lattice;
  const float* U = m_vel.u.data();
  const float* V = m_vel.v.data();
  const float* W = m_vel.w.data();
  // Rows that are whole blocks (v and w at 16, 24, 32, 64 cells) are a run each; other
  // rows (u's 17, 65, …) go as one run per plane, from the plane's first face to its last,
  // ghost columns between rows included (fewer blocks than a run per row whose last
  // block overlaps the one before).
  // Columns i0 … i0 + count − 1 of each row (u: without the prescribed ±X columns, see
  // m_uColumns).
  // The results go straight into the next field, which shares the lattice (a plane run's
  // ghost columns get values too; the projection's last pass fills every ghost again).
  const auto component = [&](int c, int rowFrom, int rowTo, int planes, std::vector<float>& dst, int i0, int count) {
    for (int k = 0; k < planes; ++k) {
      if (m_skipPlane[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] != 0) continue;
      const std::ptrdiff_t first = L.at(i0, rowFrom, k), last = L.at(i0 + count - 1, rowTo - 1, k);
      if (count % 8 == 0) advectLatticeRuns(c, U, V, W, L.sy, L.sz, tx, ty, tz, first, count, rowTo - rowFrom, dst.data());
      else advectLatticeRuns(c, U, V, W, L.sy, L.sz, tx, ty, tz, first, last - first + 1, 1, dst.data());
    }
  };
  component(0, 0, ny, nz, m_next.u, m_uColumns[0], m_uColumns[1]);
  // v's bottom and top rows are the ground and the lid (closed, zeroed by the boundary pass).
  component(1, 1, ny, nz, m_next.v, 0, nx);
  for (int k = 0; k < nz; ++k) {
    std::fill_n(m_next.v.data() + m_vel.vIndex(0, 0, k), nx, 0.0f);
    std::fill_n(m_next.v.data() + m_vel.vIndex(0, ny, k), nx, 0.0f);
  }
  component(2, 0, ny, nz + 1, m_next.w, 0, nx);
  std::swap(m_vel.u, m_next.u);
  std::swap(m_vel.v, m_next.v);
  std::swap(m_vel.w, m_next.w);
}

void WindField::diffuse(double dtS) {
  // Implicit diffusion (Stam 1999, §2.2): (1 − ν dt ∇²) u_new = u, solved by Jacobi
  // sweeps until the update is below 1e-6 of the field, a few roundings of the
  // single-precision field (it cannot settle closer than that; the system is strongly
  // diagonally dominant for air, so a few sweeps converge); edges are zero-gradient.
  const double nu = m_def.solver.viscosityM2ps;
  const double ax = nu * dtS / (m_vel.cellM.x() * m_vel.cellM.x());
  const double ay = nu * dtS / (m_vel.cellM.y() * m_vel.cellM.y());
  const double az = nu * dtS / (m_vel.cellM.z() * m_vel.cellM.z());
  const double denom = 1.0 + 2.0 * (ax + ay + az);
  const auto solve = [&](std::vector<float>& f, std::vector<float>& scratch, int sx, int sy, int sz) {
    const auto slot = [this](int a, int b, int c) { return m_vel.slot(a, b, c); };
    const std::vector<float> source = f;
    for (int sweep = 0; sweep < 100; ++sweep) {
      double change = 0.0, size = 0.0;
      for (int k = 0; k < sz; ++k)
        for (int j = 0; j < sy; ++j)
          for (int i = 0; i < sx; ++i) {
            const auto at = [&](int a, int b, int c) {
              return static_cast<double>(
                  f[slot(std::clamp(a, 0, sx - 1), std::clamp(b, 0, sy - 1), std::clamp(c, 0, sz - 1))]);
            };
            const std::size_t idx = slot(i, j, k);
            const double x = (static_cast<double>(source[idx]) + ax * (at(i - 1, j, k) + at(i + 1, j, k)) + ay * (at(i, j - 1, k) + at(i, j + 1, k)) +
                              az * (at(i, j, k - 1) + at(i, j, k + 1))) / denom;
            change = std::max(change, std::abs(x - static_cast<double>(f[idx])));
            size = std::max(size, std::abs(x));
            scratch[idx] = static_cast<float>(x);
          }
      std::swap(f, scratch);
      if (change <= 1e-6 * size) break;
    }
  };
  solve(m_vel.u, m_next.u, m_vel.nx + 1, m_vel.ny, m_vel.nz);
  solve(m_vel.v, m_next.v, m_vel.nx, m_vel.ny + 1, m_vel.nz);
  solve(m_vel.w, m_next.w, m_vel.nx, m_vel.ny, m_vel.nz + 1);
}

void WindField::applyBoundaries() {
  const Vec3 d = windDirection(m_directionDeg);
  const Vec3 cross(-d.z(), 0.0, d.x());
  m_inflowMps = m_speedMps * (m_gusts.speedFactor() * d + m_gusts.crossFraction() * cross +
                              m_gusts.verticalFraction() * worldUp());
  imposeInflow(m_vel, m_inflowMps);
}

void WindField::imposeInflow(MacVelocity& field, const Vec3& inflowMps) const {
  std::array<std::vector<float>*, 3> comps{&field.u, &field.v, &field.w};
  for (std::size_t s = 0; s < 6; ++s) {
    if (m_outflow[s]) continue;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      float* f = comps[axis]->data();
      const double value = inflowMps[static_cast<Eigen::Index>(axis)];
      const double* factors = m_inflowFactors[s][axis].data();
      for (const FaceRun& run : m_inflowRuns[s][axis]) setRunFaces(f, run.start, run.count, run.stride, factors + run.from, value);
    }
  }
  // Terrain faces and the ground/lid carry no normal flow.
  for (std::size_t c = 0; c < 3; ++c) {
    float* f = comps[c]->data();
    for (const FaceRun& run : m_closedRuns[c]) setRunFaces(f, run.start, run.count, run.stride, nullptr, 0.0);
  }
  // Why: each cell of the inflow plane gets the inner normal face that makes it
  // divergence-free, so the plane is a complete, consistent boundary: the pressure
  // problem starts behind it and no step leaves divergence in it for CG to chase.
  // (The ±X planes' run first: the ±Z planes' tangential faces include their inner faces.)
  const std::array<double, 3> h{field.cellM.x(), field.cellM.y(), field.cellM.z()};
  for (const InnerRun& run : m_innerRuns)
    innerFacesRun(comps[run.axis]->data(), comps[run.tangentA]->data(), comps[run.tangentB]->data(), h[run.tangentA],
                  h[run.tangentB], run);
}

SolverStats WindField::projectAndCopy(double tolerance, int maxIterations, const Vec3& inflowChange) {
  // Why: the projection's last pass fills the field's ghost slots, which the next
  // advection reads, and finds the largest speeds (one pass less per step); advect()
  // makes them itself when it did not.
  GhostedField& ghosts = *m_ghosts;
  ghosts = GhostedField{};
  m_pressure->setGhostedField(&ghosts);
  return m_pressure->project(m_vel, tolerance, maxIterations, inflowChange);
}

void WindField::step(double dtS) {
  TAKO_PROFILE_SCOPE("fluid.step");
  assert(dtS > 0.0);
  m_gusts.step(dtS);
  advect(dtS);
  if (m_def.solver.viscosityM2ps > 0.0) diffuse(dtS);
  applyBoundaries();
  m_stats = projectAndCopy(m_def.solver.tolerance, static_cast<int>(m_def.solver.maxIterations), m_inflowMps - m_lastInflowMps);
  m_lastInflowMps = m_inflowMps;
  m_timeS += dtS;
}

bool WindField::isSolid(int i, int j, int k) const {
  return m_pressure->solidCells()[static_cast<std::size_t>(i + m_vel.nx * (j + m_vel.ny * k))] != 0;
}

std::shared_ptr<const WindSnapshot> WindField::snapshot() const {
  auto s = std::make_shared<WindSnapshot>();
  s->velocity = m_vel;
  s->solidCells = m_pressure->solidCells();
  s->timeS = m_timeS;
  s->stats = m_stats;
  return s;
}

double WindField::divergenceRms() const { return m_pressure->divergenceRms(m_vel); }

double WindField::advectionGhostMismatchMps() const {
  // Against a fresh fill of a copy of the field: every slot (faces and ghosts) and each
  // component's largest |value|.
  const GhostedField& ghosts = *m_ghosts;
  if (!ghosts.fresh) return -1.0;
  MacVelocity fresh = m_vel;
  fresh.fillGhosts();
  const int nx = m_vel.nx, ny = m_vel.ny, nz = m_vel.nz;
  const std::size_t o = m_vel.slot(0, 0, 0);
  const std::ptrdiff_t dj = m_vel.sy, dk = m_vel.sz;
  const std::array<double, 3> biggest{largestFace(fresh.u.data() + o, nx + 1, ny, nz, dj, dk),
                                      largestFace(fresh.v.data() + o, nx, ny + 1, nz, dj, dk),
                                      largestFace(fresh.w.data() + o, nx, ny, nz + 1, dj, dk)};
  double worst = 0.0;
  for (std::size_t c = 0; c < 3; ++c) worst = std::max(worst, std::abs(biggest[c] - ghosts.maxAbsMps[c]));
  const std::array<const std::vector<float>*, 3> now{&m_vel.u, &m_vel.v, &m_vel.w}, ref{&fresh.u, &fresh.v, &fresh.w};
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t q = 0; q < now[c]->size(); ++q)
      worst = std::max(worst, std::abs(static_cast<double>((*now[c])[q]) - static_cast<double>((*ref[c])[q])));
  return worst;
}

void WindField::hashInto(StateHash& h) const {
  h.add(m_timeS);
  h.add(m_speedMps);
  h.add(m_directionDeg);
  for (float x : m_vel.u) h.add(x);
  for (float x : m_vel.v) h.add(x);
  for (float x : m_vel.w) h.add(x);
  m_gusts.hashInto(h);
  m_pressure->hashInto(h);
}

}  // namespace tako::fluid
