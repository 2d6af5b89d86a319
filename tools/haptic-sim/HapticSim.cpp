#include "HapticSim.h"

#include <tako/haptics/OscProtocol.h>

#include <cmath>
#include <utility>

namespace tako::hapticsim {

namespace osc = haptics::osc;
using haptics::OscArg;
using haptics::OscMessage;

Result<HapticSim> HapticSim::create(const HapticSimDef& def) {
  if (def.takoPort == 0) return makeError("", "port", "expected Tako's OSC port (1-65535)");
  if (!(def.handMassKg > 0.0) || !(def.handStiffnessNpm >= 0.0) || !(def.handDampingNspm >= 0.0) || !allFinite(def.restPositionM)) {
    return makeError("", "hand", "expected mass > 0, stiffness >= 0, damping >= 0, a finite rest position");
  }
  if (def.mode == Mode::Script && !def.script) return makeError("", "script", "script mode needs a script");
  if (def.script) TAKO_TRY(haptics::validate(*def.script));
  auto socket = haptics::OscSocket::bindLoopback(0);
  if (!socket) return socket.error();
  return HapticSim(def, std::move(*socket));
}

HapticSim::HapticSim(const HapticSimDef& def, haptics::OscSocket socket) : m_def(def), m_socket(std::move(socket)) {
  m_tako.port = def.takoPort;
  if (def.script) m_motion.emplace(*def.script);
  m_positionM = m_motion ? m_motion->sample(0.0).positionM : def.restPositionM;
  m_sendTimesS.assign(4096, -1.0);
}

Status HapticSim::sendHello() {
  const auto& l = m_def.limits;
  return m_socket.send(m_tako, OscMessage{osc::kHelloPath, osc::kHelloTypes,
                                          {OscArg::float32(static_cast<float>(l.workspaceRadiusM)), OscArg::float32(static_cast<float>(l.maxForceN)),
                                           OscArg::float32(static_cast<float>(l.stiffnessNpm))}});
}

Status HapticSim::sendBye() { return m_socket.send(m_tako, OscMessage{osc::kByePath, osc::kByeTypes, {}}); }

void HapticSim::recordRoundTrips(std::size_t capacity) {
  m_roundTripsS.clear();
  m_roundTripsS.reserve(capacity);
}

int HapticSim::receiveForces(double nowS) {
  int received = 0;
  haptics::OscEndpoint from;
  while (m_socket.receive(m_buffer, from)) {
    const bool ok = haptics::decodeOsc(m_buffer.data(), m_buffer.size(), m_message) == haptics::OscDecode::Ok &&
                    m_message.path == osc::kForcePath && m_message.types == osc::kForceTypes;
    if (!ok) {
      ++m_stats.badPackets;
      continue;
    }
    const Vec3 f(m_message.args[1].f, m_message.args[2].f, m_message.args[3].f);
    // A real device driver refuses what it cannot render; so does this one.
    if (!allFinite(f) || f.norm() > m_def.limits.maxForceN * (1.0 + 1e-6)) {
      ++m_stats.badPackets;
      continue;
    }
    m_forceN = f;
    m_lastForceS = nowS;
    m_hasForce = true;
    const std::int32_t echo = m_message.args[0].i;
    // Round trip: from sending a state to the first force that used it.
    if (echo != m_stats.lastEcho && echo > 0) {
      double& sentS = m_sendTimesS[static_cast<std::size_t>(echo) % m_sendTimesS.size()];
      if (sentS >= 0.0 && m_roundTripsS.size() < m_roundTripsS.capacity()) m_roundTripsS.push_back(nowS - sentS);
      sentS = -1.0;
    }
    m_stats.lastEcho = echo;
    ++m_stats.forcesReceived;
    ++received;
  }
  return received;
}

Status HapticSim::step(double nowS, double dtS) {
  receiveForces(nowS);
  // The bridge's own watchdog: Tako silent for 10 ms means no force.
  if (!m_hasForce || nowS - m_lastForceS > 0.010) m_forceN.setZero();
  haptics::DeviceSample target;
  if (m_motion) {
    target = m_motion->sample(nowS);
  } else {
    target.positionM = m_def.restPositionM;
  }
  m_buttons = target.buttons;
  m_reelRateMps = target.reelRateMps;
  if (m_def.mode == Mode::Script) {
    m_positionM = target.positionM;
    m_velocityMps = target.velocityMps;
  } else {
    // The hand: m a = F_tako + k (rest − x) − c v, semi-implicit Euler (stable for
    // dt well below 2/ω = 2·sqrt(m/k) ≈ 89 ms).
    const Vec3 accel = (m_forceN + m_def.handStiffnessNpm * (target.positionM - m_positionM) - m_def.handDampingNspm * m_velocityMps) / m_def.handMassKg;
    m_velocityMps += accel * dtS;
    m_positionM += m_velocityMps * dtS;
  }
  // The mechanical stops of the workspace.
  const double r = m_positionM.norm();
  if (r > m_def.limits.workspaceRadiusM) {
    m_positionM *= m_def.limits.workspaceRadiusM / r;
    m_velocityMps.setZero();
  }
  ++m_sequence;
  m_sendTimesS[static_cast<std::size_t>(m_sequence) % m_sendTimesS.size()] = nowS;
  OscMessage state{osc::kStatePath, osc::kStateTypes,
                   {OscArg::int32(m_sequence), OscArg::float32(static_cast<float>(m_positionM.x())),
                    OscArg::float32(static_cast<float>(m_positionM.y())), OscArg::float32(static_cast<float>(m_positionM.z())),
                    OscArg::float32(static_cast<float>(m_velocityMps.x())), OscArg::float32(static_cast<float>(m_velocityMps.y())),
                    OscArg::float32(static_cast<float>(m_velocityMps.z())), OscArg::int32(static_cast<std::int32_t>(m_buttons)),
                    OscArg::float32(static_cast<float>(m_reelRateMps))}};
  TAKO_TRY(m_socket.send(m_tako, state));
  ++m_stats.statesSent;
  return Status::success();
}

}  // namespace tako::hapticsim
