#include "tako/physics/StringContact.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tako::physics {
namespace {

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// Cells are packed into one 64-bit key, 21 bits per axis: ±2^20 cells of ≥ 0.1 m
// cover ±100 km, far beyond any field.
constexpr std::int64_t kCellOffset = std::int64_t{1} << 20;
constexpr int kMaxCellsPerAxis = 64;

std::int64_t cellIndex(double coordinateM, double inverseCellM) {
  const double c = std::floor(coordinateM * inverseCellM);
  return static_cast<std::int64_t>(std::clamp(c, -static_cast<double>(kCellOffset), static_cast<double>(kCellOffset - 1)));
}

std::uint64_t cellKey(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (static_cast<std::uint64_t>(ix + kCellOffset) << 42) | (static_cast<std::uint64_t>(iy + kCellOffset) << 21) |
         static_cast<std::uint64_t>(iz + kCellOffset);
}

bool overlap(const BroadPhaseBox& a, const BroadPhaseBox& b) {
  return a.minM.x() <= b.maxM.x() && b.minM.x() <= a.maxM.x() && a.minM.y() <= b.maxM.y() && b.minM.y() <= a.maxM.y() &&
         a.minM.z() <= b.maxM.z() && b.minM.z() <= a.maxM.z();
}

}  // namespace

SegmentClosestPoints closestPointsSegmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Minimise |p0 + s·d1 − q0 − t·d2|² over the unit square (Ericson, Real-Time Collision
  // Detection, §5.1.9): the unconstrained minimum in s, clamped, then t for that s,
  // clamped, and s again for a clamped t. Exact for non-parallel segments; parallel ones
  // take s = 0, which is one of the closest pairs.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-24;  // m²: a segment shorter than 1e-12 m is a point
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    s = t = 0.0;
  } else if (a <= kTiny) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denominator = a * e - b * b;
      // Relative test: sin² of the angle between the segments below 1e-12 counts as parallel.
      s = denominator > 1e-12 * a * e ? clamp01((b * f - c * e) / denominator) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  SegmentClosestPoints out;
  out.s = s;
  out.t = t;
  out.pointOnFirstM = p0 + s * d1;
  out.pointOnSecondM = q0 + t * d2;
  out.distanceM = (out.pointOnFirstM - out.pointOnSecondM).norm();
  return out;
}

SegmentClosestPoints closestPointsSegmentRectangle(const Vec3& p0, const Vec3& p1, double halfXM, double halfYM) {
  // A segment that crosses the plane z = 0 inside the rectangle touches it.
  const double z0 = p0.z(), z1 = p1.z();
  if ((z0 <= 0.0 && z1 >= 0.0) || (z0 >= 0.0 && z1 <= 0.0)) {
    const double s = z0 == z1 ? 0.0 : z0 / (z0 - z1);
    const Vec3 x = p0 + s * (p1 - p0);
    if (std::abs(x.x()) <= halfXM && std::abs(x.y()) <= halfYM) {
      SegmentClosestPoints out;
      out.s = s;
      out.pointOnFirstM = x;
      out.pointOnSecondM = Vec3(x.x(), x.y(), 0.0);
      out.distanceM = 0.0;
      return out;
    }
  }
  // Otherwise the distance (a convex function) is least at an end of the segment
  // over the rectangle, or between the segment and one of the rectangle's edges.
  SegmentClosestPoints best;
  best.distanceM = std::numeric_limits<double>::infinity();
  const auto consider = [&](const SegmentClosestPoints& c) {
    if (c.distanceM < best.distanceM) best = c;
  };
  for (int end = 0; end < 2; ++end) {
    const Vec3& p = end == 0 ? p0 : p1;
    SegmentClosestPoints c;
    c.s = end;
    c.pointOnFirstM = p;
    c.pointOnSecondM = Vec3(std::clamp(p.x(), -halfXM, halfXM), std::clamp(p.y(), -halfYM, halfYM), 0.0);
    c.distanceM = (c.pointOnFirstM - c.pointOnSecondM).norm();
    consider(c);
  }
  const Vec3 corners[4] = {Vec3(-halfXM, -halfYM, 0.0), Vec3(halfXM, -halfYM, 0.0), Vec3(halfXM, halfYM, 0.0),
                           Vec3(-halfXM, halfYM, 0.0)};
  for (int e = 0; e < 4; ++e) {
    SegmentClosestPoints c = closestPointsSegmentSegment(p0, p1, corners[e], corners[(e + 1) % 4]);
    c.t = 0.0;
    consider(c);
  }
  return best;
}

void SegmentGrid::findPairs(std::span<const BroadPhaseBox> boxes, double cellSizeM,
                            std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairsOut) {
  pairsOut.clear();
  m_entries.clear();
  const double inverseCell = 1.0 / cellSizeM;
  // Enter every box into the cells it overlaps.
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const BroadPhaseBox& b = boxes[i];
    const std::int64_t x0 = cellIndex(b.minM.x(), inverseCell), y0 = cellIndex(b.minM.y(), inverseCell),
                       z0 = cellIndex(b.minM.z(), inverseCell);
    const std::int64_t x1 = std::min(cellIndex(b.maxM.x(), inverseCell), x0 + kMaxCellsPerAxis - 1);
    const std::int64_t y1 = std::min(cellIndex(b.maxM.y(), inverseCell), y0 + kMaxCellsPerAxis - 1);
    const std::int64_t z1 = std::min(cellIndex(b.maxM.z(), inverseCell), z0 + kMaxCellsPerAxis - 1);
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y)
        for (std::int64_t z = z0; z <= z1; ++z) m_entries.push_back({cellKey(x, y, z), static_cast<std::uint32_t>(i)});
  }
  std::sort(m_entries.begin(), m_entries.end());
  // Within each cell, every pair from different groups whose boxes overlap; a pair is
  // kept only in the cell of its overlap's low corner, so it is reported once.
  for (std::size_t begin = 0; begin < m_entries.size();) {
    std::size_t end = begin + 1;
    while (end < m_entries.size() && m_entries[end].cell == m_entries[begin].cell) ++end;
    for (std::size_t a = begin; a < end; ++a) {
      const BroadPhaseBox& ba = boxes[m_entries[a].box];
      for (std::size_t b = a + 1; b < end; ++b) {
        const BroadPhaseBox& bb = boxes[m_entries[b].box];
        if (ba.group == bb.group || !overlap(ba, bb)) continue;
        const std::uint64_t low = cellKey(cellIndex(std::max(ba.minM.x(), bb.minM.x()), inverseCell),
                                          cellIndex(std::max(ba.minM.y(), bb.minM.y()), inverseCell),
                                          cellIndex(std::max(ba.minM.z(), bb.minM.z()), inverseCell));
        if (low != m_entries[begin].cell) continue;
        pairsOut.emplace_back(std::min(m_entries[a].box, m_entries[b].box), std::max(m_entries[a].box, m_entries[b].box));
      }
    }
    begin = end;
  }
  std::sort(pairsOut.begin(), pairsOut.end());
}

}  // namespace tako::physics
