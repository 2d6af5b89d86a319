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
  // Group the entries by cell in an open-addressing hash table (at most half full), each
  // cell holding a list of its entries: linear in the entries, where sorting them cost
  // O(E log E) and was most of the broad phase. The order in which cells and boxes are
  // visited does not matter: each pair is reported in one cell only, and the pairs are
  // sorted at the end, so the result is the same set in the same order.
  std::size_t capacity = 16;
  int shift = 60;
  while (capacity < 2 * m_entries.size()) {
    capacity *= 2;
    --shift;
  }
  m_slotCell.assign(capacity, kEmptySlot);
  m_slotHead.resize(capacity);
  m_next.resize(m_entries.size());
  m_usedSlots.clear();
  for (std::size_t e = 0; e < m_entries.size(); ++e) {
    const std::uint64_t key = m_entries[e].cell;
    // Fibonacci hashing: the top bits of key × 2^64/φ.
    std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
    while (m_slotCell[slot] != kEmptySlot && m_slotCell[slot] != key) slot = (slot + 1) & (capacity - 1);
    if (m_slotCell[slot] == kEmptySlot) {
      m_slotCell[slot] = key;
      m_next[e] = kEndOfList;
      m_usedSlots.push_back(static_cast<std::uint32_t>(slot));
    } else {
      m_next[e] = m_slotHead[slot];
    }
    m_slotHead[slot] = static_cast<std::uint32_t>(e);
  }
  // Within each cell, every pair from different groups whose boxes overlap; a pair is
  // kept only in the cell of its overlap's low corner, so it is reported once.
  for (const std::uint32_t slot : m_usedSlots) {
    const std::uint64_t cell = m_slotCell[slot];
    m_cellBoxes.clear();
    for (std::uint32_t e = m_slotHead[slot]; e != kEndOfList; e = m_next[e]) m_cellBoxes.push_back(m_entries[e].box);
    if (m_cellBoxes.size() < 2) continue;
    for (std::size_t a = 0; a < m_cellBoxes.size(); ++a) {
      const BroadPhaseBox& ba = boxes[m_cellBoxes[a]];
      for (std::size_t b = a + 1; b < m_cellBoxes.size(); ++b) {
        const BroadPhaseBox& bb = boxes[m_cellBoxes[b]];
        if (ba.group == bb.group || !overlap(ba, bb)) continue;
        const std::uint64_t low = cellKey(cellIndex(std::max(ba.minM.x(), bb.minM.x()), inverseCell),
                                          cellIndex(std::max(ba.minM.y(), bb.minM.y()), inverseCell),
                                          cellIndex(std::max(ba.minM.z(), bb.minM.z()), inverseCell));
        if (low != cell) continue;
        pairsOut.emplace_back(std::min(m_cellBoxes[a], m_cellBoxes[b]), std::max(m_cellBoxes[a], m_cellBoxes[b]));
      }
    }
  }
  std::sort(pairsOut.begin(), pairsOut.end());
}

}  // namespace tako::physics
