#include "tako/haptics/OscDevice.h"

#include "tako/haptics/OscProtocol.h"

#include <algorithm>
#include <cmath>

namespace tako::haptics {

OscDevice::OscDevice(const OscDeviceDef& def) : m_def(def), m_limits(def.limits) {}

Status OscDevice::open() {
  auto socket = OscSocket::bindLoopback(m_def.port);
  if (!socket) return socket.error();
  m_socket.emplace(std::move(*socket));
  m_port.store(m_socket->port(), std::memory_order_relaxed);
  m_limits = m_def.limits;
  m_sample = {};
  m_peer.reset();
  m_lastSequence.reset();
  m_connected = false;
  return Status::success();
}

void OscDevice::close() {
  m_socket.reset();
  m_connected = false;
  m_peer.reset();
}

DeviceSample OscDevice::read(double nowS) {
  if (!m_socket) {
    m_connected = false;
    return {};
  }
  // A bounded amount of work per tick, whatever arrives: a flood costs at most
  // maxPacketsPerTick decodes and maxDiscardsPerTick reads, and the rest waits
  // in (or overflows) the socket buffer.
  OscEndpoint from;
  int decoded = 0;
  while (decoded < m_def.maxPacketsPerTick && m_socket->receive(m_buffer, from)) {
    ++decoded;
    count(m_packets);
    if (decodeOsc(m_buffer.data(), m_buffer.size(), m_message) != OscDecode::Ok) {
      count(m_malformed);
      continue;
    }
    handle(m_message, from, nowS);
  }
  if (decoded == m_def.maxPacketsPerTick) {
    count(m_floodTicks);
    for (int k = 0; k < m_def.maxDiscardsPerTick && m_socket->receive(m_buffer, from); ++k) count(m_floodDiscarded);
  }
  // Unplugged: said bye, or silent for longer than the timeout.
  const bool wasConnected = m_connected;
  m_connected = m_peer.has_value() && m_sample.valid && nowS - m_lastStateS <= m_def.silenceTimeoutS;
  if (wasConnected && !m_connected && m_peer) {
    // Tell a bridge that went quiet to let go, once.
    OscMessage zero{osc::kForcePath, osc::kForceTypes,
                    {OscArg::int32(m_lastSequence.value_or(0)), OscArg::float32(0.0f), OscArg::float32(0.0f), OscArg::float32(0.0f)}};
    if (!m_socket->send(*m_peer, zero).ok()) count(m_sendErrors);
  }
  return m_connected ? m_sample : DeviceSample{};
}

void OscDevice::handle(const OscMessage& message, const OscEndpoint& from, double nowS) {
  if (message.path == osc::kStatePath) {
    if (message.types != osc::kStateTypes) return count(m_wrongTypes);
    const auto& a = message.args;
    const Vec3 position(a[1].f, a[2].f, a[3].f);
    const Vec3 velocity(a[4].f, a[5].f, a[6].f);
    const double reel = a[8].f;
    const bool inRange = allFinite(position) && allFinite(velocity) && std::isfinite(reel) &&
                         position.cwiseAbs().maxCoeff() <= m_def.maxPositionM && velocity.norm() <= m_def.maxSpeedMps &&
                         std::abs(reel) <= m_def.maxReelRateMps && a[7].i >= 0 && a[7].i <= 0xFFFF;
    if (!inRange) return count(m_outOfRange);
    // Sequence numbers wrap: newer means a positive signed difference.
    const std::int32_t sequence = a[0].i;
    if (m_lastSequence && static_cast<std::int32_t>(static_cast<std::uint32_t>(sequence) - static_cast<std::uint32_t>(*m_lastSequence)) <= 0) {
      return count(m_stale);
    }
    m_lastSequence = sequence;
    m_sample.positionM = position;
    m_sample.velocityMps = velocity;
    m_sample.buttons = static_cast<std::uint32_t>(a[7].i);
    m_sample.reelRateMps = reel;
    m_sample.valid = true;
    m_peer = from;
    m_lastStateS = nowS;
    return count(m_accepted);
  }
  if (message.path == osc::kHelloPath) {
    if (message.types != osc::kHelloTypes) return count(m_wrongTypes);
    const double radiusM = message.args[0].f;
    const double maxForceN = message.args[1].f;
    const double stiffness = message.args[2].f;
    const bool inRange = std::isfinite(radiusM) && std::isfinite(maxForceN) && std::isfinite(stiffness) && radiusM > 0.0 &&
                         radiusM <= m_def.maxPositionM && maxForceN > 0.0 && maxForceN <= 1000.0 && stiffness > 0.0 && stiffness <= 1e6;
    if (!inRange) return count(m_outOfRange);
    // A bridge may lower the force limit, never raise it above ours.
    m_limits.workspaceRadiusM = radiusM;
    m_limits.maxForceN = std::min(m_def.limits.maxForceN, maxForceN);
    m_limits.stiffnessNpm = stiffness;
    m_peer = from;
    m_lastSequence.reset();
    return count(m_accepted);
  }
  if (message.path == osc::kByePath) {
    if (message.types != osc::kByeTypes) return count(m_wrongTypes);
    m_peer.reset();
    m_sample = {};
    m_lastSequence.reset();
    m_limits = m_def.limits;
    return count(m_accepted);
  }
  count(m_unknown);
}

void OscDevice::writeForce(const Vec3& forceDeviceN, double) {
  if (!m_socket || !m_connected || !m_peer) return;
  OscMessage message{osc::kForcePath, osc::kForceTypes,
                     {OscArg::int32(m_lastSequence.value_or(0)), OscArg::float32(static_cast<float>(forceDeviceN.x())),
                      OscArg::float32(static_cast<float>(forceDeviceN.y())), OscArg::float32(static_cast<float>(forceDeviceN.z()))}};
  if (m_socket->send(*m_peer, message).ok()) {
    count(m_forcesSent);
  } else {
    count(m_sendErrors);
  }
}

OscStats OscDevice::stats() const {
  OscStats s;
  s.packets = m_packets.load(std::memory_order_relaxed);
  s.accepted = m_accepted.load(std::memory_order_relaxed);
  s.malformed = m_malformed.load(std::memory_order_relaxed);
  s.wrongTypes = m_wrongTypes.load(std::memory_order_relaxed);
  s.unknownAddress = m_unknown.load(std::memory_order_relaxed);
  s.outOfRange = m_outOfRange.load(std::memory_order_relaxed);
  s.stale = m_stale.load(std::memory_order_relaxed);
  s.floodDiscarded = m_floodDiscarded.load(std::memory_order_relaxed);
  s.floodTicks = m_floodTicks.load(std::memory_order_relaxed);
  s.forcesSent = m_forcesSent.load(std::memory_order_relaxed);
  s.sendErrors = m_sendErrors.load(std::memory_order_relaxed);
  return s;
}

}  // namespace tako::haptics
