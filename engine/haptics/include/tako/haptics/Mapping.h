#pragma once
/// haptics/Mapping: from the device's frame and workspace to the flyer's hand in
/// the world (scale, origin, axis permutation), with a clutch to re-centre.

#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <array>

namespace tako::haptics {

/// How device displacement becomes hand displacement:
///   hand = originWorldM + scale · A · devicePositionM + clutchOffset,
/// where A is the signed axis permutation worldAxis[i] = sign[i] · deviceAxis[axes[i]].
/// The default maps an Omni-style device frame (x right, y up, z toward the user) to a
/// flyer who faces downwind (+X): world X = −device z, Y = device y, Z = device x.
struct MappingDef {
  double scale = 10.0;                       ///< hand metres per device metre (dimensionless)
  Vec3 originWorldM = Vec3(0.0, 1.0, 0.0);   ///< hand position when the device is at its origin, world (m)
  std::array<int, 3> axes{2, 1, 0};          ///< device axis feeding world X, Y, Z (a permutation of 0, 1, 2)
  std::array<int, 3> signs{-1, 1, 1};        ///< sign of each (+1 or −1)
};

/// Checks a MappingDef: finite positive scale, finite origin, a permutation, signs ±1.
Status validate(const MappingDef& def);

/// The mapping with its clutch state. Not thread-safe: used by the servo thread.
class WorkspaceMapping {
 public:
  /// `def` must pass validate().
  explicit WorkspaceMapping(const MappingDef& def);

  /// A device-frame vector in the world frame (rotation only, no scale): for forces and directions.
  Vec3 deviceToWorld(const Vec3& deviceVector) const { return m_axes * deviceVector; }
  /// A world-frame vector in the device frame (rotation only, no scale).
  Vec3 worldToDevice(const Vec3& worldVector) const { return m_axes.transpose() * worldVector; }

  /// The hand target (world, m) for a device position (device frame, m). While
  /// `clutchHeld` the target stays where it was when the clutch closed; on release
  /// the offset is re-taken so the hand continues from there without a jump.
  Vec3 update(const Vec3& devicePositionM, bool clutchHeld);
  /// Drops the clutch offset: the device origin maps to originWorldM again.
  void recentre();
  /// True while the clutch is held.
  bool clutched() const { return m_clutched; }
  /// The accumulated clutch offset, world (m).
  const Vec3& clutchOffsetWorldM() const { return m_offsetWorldM; }
  /// The definition it was built with.
  const MappingDef& def() const { return m_def; }

 private:
  Vec3 raw(const Vec3& devicePositionM) const;
  MappingDef m_def;
  Mat3 m_axes;
  Vec3 m_offsetWorldM = Vec3::Zero();
  Vec3 m_heldTargetWorldM = Vec3::Zero();
  Vec3 m_lastTargetWorldM = Vec3::Zero();
  bool m_hasTarget = false;
  bool m_clutched = false;
};

}  // namespace tako::haptics
