#pragma once
/// haptic-sim: plays a force-feedback device over OSC, so the whole device path runs
/// on one machine. The device is either a hand held by a spring (a user who holds
/// the stylus, moved by the force Tako sends) or a scripted motion. It speaks the
/// bridge side of docs/osc-protocol.md, from a loopback socket of its own.

#include <tako/haptics/OscSocket.h>
#include <tako/haptics/ScriptedDevice.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace tako::hapticsim {

enum class Mode {
  Spring,  ///< a hand of mass m held by a spring to a rest point (or to the script, if given), pushed by Tako's force
  Script,  ///< the device position is the script, exactly
};

struct HapticSimDef {
  std::uint16_t takoPort = 0;             ///< Tako's OSC port on 127.0.0.1
  Mode mode = Mode::Spring;
  Vec3 restPositionM = Vec3::Zero();       ///< spring mode without a script: where the hand wants to be, device frame (m)
  double handMassKg = 0.3;                 ///< effective mass of hand and stylus (kg)
  double handStiffnessNpm = 150.0;         ///< the hand's grip spring (N/m)
  double handDampingNspm = 6.0;            ///< the hand's damping (N s/m); ≈ 0.45 of critical for 0.3 kg, 150 N/m
  std::optional<haptics::ScriptDef> script; ///< the motion (script mode) or the spring's moving rest point (spring mode)
  haptics::DeviceLimits limits;            ///< announced in the hello; the position stays inside workspaceRadiusM
};

/// Counters and the latest values.
struct HapticSimStats {
  std::uint64_t statesSent = 0;
  std::uint64_t forcesReceived = 0;
  std::uint64_t badPackets = 0;       ///< datagrams that were not a valid force message
  std::int32_t lastEcho = 0;          ///< the state sequence Tako echoed last
};

class HapticSim {
 public:
  /// Binds its own socket (127.0.0.1, a free port). Error on a bad definition.
  static Result<HapticSim> create(const HapticSimDef& def);

  /// Announces the device limits (the first thing a bridge sends).
  Status sendHello();
  /// Says goodbye.
  Status sendBye();
  /// One device step at time nowS (s since the start): takes the forces that
  /// arrived, advances the hand by dtS (s), sends the new state. Like any bridge
  /// (docs/osc-protocol.md) it zeroes the force when none arrived for 10 ms.
  Status step(double nowS, double dtS);
  /// Takes pending force messages without stepping (returns how many arrived).
  int receiveForces(double nowS);

  /// Blocks until a datagram from Tako is pending or timeoutMs passes (tests).
  bool waitForForce(int timeoutMs) const { return m_socket.waitReadable(timeoutMs); }

  const Vec3& positionM() const { return m_positionM; }   ///< device frame (m)
  const Vec3& velocityMps() const { return m_velocityMps; } ///< device frame (m/s)
  const Vec3& forceN() const { return m_forceN; }          ///< latest force from Tako, device frame (N)
  const HapticSimStats& stats() const { return m_stats; }
  std::uint16_t port() const { return m_socket.port(); }

  /// Keeps the round-trip time of every state whose echo comes back (s), for the bench.
  void recordRoundTrips(std::size_t capacity);
  const std::vector<double>& roundTripsS() const { return m_roundTripsS; }

 private:
  HapticSim(const HapticSimDef& def, haptics::OscSocket socket);
  HapticSimDef m_def;
  haptics::OscSocket m_socket;
  haptics::OscEndpoint m_tako;
  std::optional<haptics::ScriptedMotion> m_motion;
  Vec3 m_positionM = Vec3::Zero();
  Vec3 m_velocityMps = Vec3::Zero();
  Vec3 m_forceN = Vec3::Zero();
  std::uint32_t m_buttons = 0;
  double m_reelRateMps = 0.0;
  std::int32_t m_sequence = 0;
  double m_lastForceS = 0.0;
  bool m_hasForce = false;
  HapticSimStats m_stats;
  std::vector<double> m_sendTimesS;  // ring indexed by sequence
  std::vector<double> m_roundTripsS;
  std::vector<std::uint8_t> m_buffer;
  haptics::OscMessage m_message;
};

}  // namespace tako::hapticsim
