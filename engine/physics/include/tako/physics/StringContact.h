#pragma once
/// physics/StringContact: the geometry of string–string and kite–string contact, which
/// Bullet does not have for ropes (STACK.md, "Bullet ropes"). Exact closest points
/// between two segments and between a segment and a rectangle (a kite's sail), and a
/// uniform-grid broad phase over axis-aligned boxes whose cost grows with the number of
/// boxes, not with its square. Plain math, no Bullet; PhysicsWorld drives it each step.
/// Everything here is deterministic: fixed iteration orders, sorted vectors, no hashing
/// containers.

#include "tako/core/Math.h"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace tako::physics {

/// The closest points of two segments p(s) = p0 + s (p1 − p0) and q(t) = q0 + t (q1 − q0).
struct SegmentClosestPoints {
  double s = 0.0;                        ///< parameter on the first segment, 0–1 (–)
  double t = 0.0;                        ///< parameter on the second segment, 0–1 (–)
  Vec3 pointOnFirstM = Vec3::Zero();     ///< p(s) (m, the inputs' frame)
  Vec3 pointOnSecondM = Vec3::Zero();    ///< q(t) (m, the inputs' frame)
  double distanceM = 0.0;                ///< |p(s) − q(t)| (m)
};

/// Exact closest points of two segments (points, m, any one frame). Degenerate segments
/// (a point) and parallel ones are handled; for parallel overlapping segments the pair
/// returned is one of the (equally close) pairs, chosen deterministically.
SegmentClosestPoints closestPointsSegmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

/// The closest points of a segment and a rectangle |x| ≤ halfX, |y| ≤ halfY in the plane
/// z = 0 of the rectangle's own frame (points in that frame, m). `s` is the parameter on
/// the segment, `pointOnSecondM` the point on the rectangle, `t` unused (0). Distance 0
/// when the segment pierces the rectangle (then the piercing point is returned twice).
SegmentClosestPoints closestPointsSegmentRectangle(const Vec3& p0, const Vec3& p1, double halfXM, double halfYM);

/// An axis-aligned box for the broad phase (m, world) with its owner's group: boxes of
/// the same group are never paired (a kite's own string pieces, its own body).
struct BroadPhaseBox {
  Vec3 minM = Vec3::Zero();
  Vec3 maxM = Vec3::Zero();
  std::uint32_t group = 0;
};

/// A uniform grid over boxes. Each box is entered into every cell it overlaps; the
/// entries are grouped by cell in a hash table, and each pair of boxes from different
/// groups that share a cell is reported once (in the cell holding the low corner of their
/// overlap). The cost is O(B) for B boxes of about the cell's size, plus the pairs found,
/// independent of how many pairs of boxes are far apart.
class SegmentGrid {
 public:
  /// Finds the overlapping pairs (i < j, indices into `boxes`) of boxes from different
  /// groups, sorted by (i, j), into `pairsOut` (cleared first). `cellSizeM` (m) should be
  /// about the largest box's size; boxes larger than 64 cells along an axis are clamped
  /// to a box of the first 64 cells (they still pair with neighbours there).
  void findPairs(std::span<const BroadPhaseBox> boxes, double cellSizeM,
                 std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairsOut);

 private:
  struct Entry {
    std::uint64_t cell;
    std::uint32_t box;
  };
  static constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};  // no cell key has its top bit set
  static constexpr std::uint32_t kEndOfList = ~std::uint32_t{0};
  // All reused between calls.
  std::vector<Entry> m_entries;             // (cell, box) for every cell a box overlaps
  std::vector<std::uint64_t> m_slotCell;    // hash table: the cell in each slot, or kEmptySlot
  std::vector<std::uint32_t> m_slotHead;    // hash table: the slot's first entry
  std::vector<std::uint32_t> m_next;        // per entry: the next entry of its cell
  std::vector<std::uint32_t> m_usedSlots;   // slots holding a cell, in order of first use
  std::vector<std::uint32_t> m_cellBoxes;   // the boxes of the cell being paired
};

/// How strings wear each other: per segment, wear grows by the other line's
/// abrasiveness × normal force × sliding speed × dt (N m, i.e. J), and a segment whose
/// wear reaches its line's cut strength parts. So a contact of normal force F sliding at
/// speed v cuts a segment of strength W in W / (a · F · v).
/// (–, N m, N, m/s, s.)
inline double wearRateNmPerS(double otherAbrasiveness, double normalForceN, double slidingSpeedMps) {
  return otherAbrasiveness * normalForceN * slidingSpeedMps;
}

}  // namespace tako::physics
