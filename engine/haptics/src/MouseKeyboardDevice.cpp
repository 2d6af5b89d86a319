#include "tako/haptics/MouseKeyboardDevice.h"

#include <cmath>

namespace tako::haptics {

MouseKeyboardDevice::MouseKeyboardDevice(const MouseKeyboardDef& def) : m_def(def) {}

Status MouseKeyboardDevice::open() {
  if (!(m_def.metresPerPixel > 0.0) || !(m_def.workspaceRadiusM > 0.0) || !(m_def.maxForceN > 0.0) ||
      !std::isfinite(m_def.metresPerWheelClick + m_def.reelRateMps)) {
    return makeError("", "mouse_keyboard", "expected positive finite scales and limits");
  }
  m_open = true;
  m_hasRead = false;
  return Status::success();
}

DeviceLimits MouseKeyboardDevice::limits() const {
  DeviceLimits l;
  l.workspaceRadiusM = m_def.workspaceRadiusM;
  l.maxForceN = m_def.maxForceN;
  l.stiffnessNpm = 1.0;  // nothing is rendered; a nominal value
  return l;
}

void MouseKeyboardDevice::dragButton(bool down) { m_dragging = down; }

void MouseKeyboardDevice::mouseMotion(double dxPx, double dyPx) {
  if (!m_dragging || !std::isfinite(dxPx) || !std::isfinite(dyPx)) return;
  // Screen right is device +x, screen up (−dy) is device +y.
  m_input.positionM += m_def.metresPerPixel * Vec3(dxPx, -dyPx, 0.0);
  const double r = m_input.positionM.norm();
  if (r > m_def.workspaceRadiusM) m_input.positionM *= m_def.workspaceRadiusM / r;
  publish();
}

void MouseKeyboardDevice::mouseWheel(double clicks) {
  if (!std::isfinite(clicks)) return;
  m_input.positionM.z() -= m_def.metresPerWheelClick * clicks;
  const double r = m_input.positionM.norm();
  if (r > m_def.workspaceRadiusM) m_input.positionM *= m_def.workspaceRadiusM / r;
  publish();
}

void MouseKeyboardDevice::reelKeys(bool payOut, bool reelIn) {
  m_input.reelRateMps = m_def.reelRateMps * ((payOut ? 1.0 : 0.0) - (reelIn ? 1.0 : 0.0));
  publish();
}

void MouseKeyboardDevice::setButton(std::uint32_t bit, bool down) {
  m_input.buttons = down ? (m_input.buttons | bit) : (m_input.buttons & ~bit);
  publish();
}

void MouseKeyboardDevice::clutchKey(bool down) { setButton(kButtonClutch, down); }
void MouseKeyboardDevice::primaryKey(bool down) { setButton(kButtonPrimary, down); }

DeviceSample MouseKeyboardDevice::read(double nowS) {
  if (!m_open) return {};
  m_inputs.read(m_latest);
  DeviceSample s;
  s.positionM = m_latest.positionM;
  // Mouse events come in bursts: the velocity is the finite difference per servo tick.
  const double dtS = m_hasRead ? nowS - m_lastReadS : 0.0;
  s.velocityMps = dtS > 0.0 ? Vec3((m_latest.positionM - m_lastPositionM) / dtS) : Vec3::Zero();
  m_lastPositionM = m_latest.positionM;
  m_lastReadS = nowS;
  m_hasRead = true;
  s.buttons = m_latest.buttons;
  s.reelRateMps = m_latest.reelRateMps;
  s.valid = true;
  return s;
}

}  // namespace tako::haptics
