#include "tako/haptics/Mapping.h"

#include <cassert>
#include <cmath>
#include <string>

namespace tako::haptics {

Status validate(const MappingDef& def) {
  if (!std::isfinite(def.scale) || def.scale <= 0.0) return makeError("", "mapping.scale", "expected a finite number > 0");
  if (!allFinite(def.originWorldM)) return makeError("", "mapping.origin_m", "expected three finite numbers");
  bool seen[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const int a = def.axes[static_cast<std::size_t>(i)];
    if (a < 0 || a > 2 || seen[a]) return makeError("", "mapping.axes", "expected a permutation of 0, 1, 2");
    seen[a] = true;
    const int s = def.signs[static_cast<std::size_t>(i)];
    if (s != 1 && s != -1) return makeError("", "mapping.signs[" + std::to_string(i) + "]", "expected +1 or -1");
  }
  return Status::success();
}

WorkspaceMapping::WorkspaceMapping(const MappingDef& def) : m_def(def), m_axes(Mat3::Zero()) {
  assert(validate(def).ok());
  // Row i picks device axis axes[i] with its sign: a signed permutation, so its
  // transpose is its inverse and forces map back without scale.
  for (int i = 0; i < 3; ++i) {
    m_axes(i, def.axes[static_cast<std::size_t>(i)]) = static_cast<double>(def.signs[static_cast<std::size_t>(i)]);
  }
}

Vec3 WorkspaceMapping::raw(const Vec3& devicePositionM) const {
  return m_def.originWorldM + m_def.scale * (m_axes * devicePositionM);
}

Vec3 WorkspaceMapping::update(const Vec3& devicePositionM, bool clutchHeld) {
  // Clutch closing: freeze the hand where it is, as haptic applications do to let
  // the user re-centre the stylus in the workspace.
  if (clutchHeld && !m_clutched) {
    m_heldTargetWorldM = m_hasTarget ? m_lastTargetWorldM : raw(devicePositionM) + m_offsetWorldM;
  }
  // Clutch opening: take the new offset so the hand continues from the frozen point.
  if (!clutchHeld && m_clutched) {
    m_offsetWorldM = m_heldTargetWorldM - raw(devicePositionM);
  }
  m_clutched = clutchHeld;
  m_lastTargetWorldM = m_clutched ? m_heldTargetWorldM : raw(devicePositionM) + m_offsetWorldM;
  m_hasTarget = true;
  return m_lastTargetWorldM;
}

void WorkspaceMapping::recentre() {
  m_offsetWorldM = Vec3::Zero();
}

}  // namespace tako::haptics
