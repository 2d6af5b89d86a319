#pragma once
/// haptics/OscDevice: a device reached over OSC/UDP on 127.0.0.1 — a bridge
/// program (a vendor SDK wrapper for a Phantom, Falcon or Force Dimension device,
/// or tools/haptic-sim) sends its state and receives the force. The address space
/// is in OscProtocol.h and docs/osc-protocol.md. Bad input is dropped and counted.

#include "tako/haptics/Device.h"
#include "tako/haptics/OscSocket.h"

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

namespace tako::haptics {

/// Settings of the OSC backend.
struct OscDeviceDef {
  std::uint16_t port = 0;            ///< UDP port on 127.0.0.1 to listen on; 0 = let the system choose
  DeviceLimits limits;               ///< the most a bridge may claim: its hello can only lower maxForceN
  double silenceTimeoutS = 0.1;      ///< no valid state for this long (s) = unplugged
  int maxPacketsPerTick = 32;        ///< datagrams decoded per servo tick; more = a flood
  int maxDiscardsPerTick = 128;      ///< datagrams thrown away undecoded per tick once the budget is spent
  double maxPositionM = 1.0;         ///< |each position component| above this is out of range (m)
  double maxSpeedMps = 10.0;         ///< |velocity| above this is out of range (m/s)
  double maxReelRateMps = 20.0;      ///< |reel rate| above this is out of range (m/s)
};

/// Counters of what arrived (readable from any thread).
struct OscStats {
  std::uint64_t packets = 0;         ///< datagrams decoded
  std::uint64_t accepted = 0;        ///< valid state, hello and bye messages
  std::uint64_t malformed = 0;       ///< not OSC, or an OSC bundle
  std::uint64_t wrongTypes = 0;      ///< a known address with the wrong type tags
  std::uint64_t unknownAddress = 0;  ///< an address this protocol does not have
  std::uint64_t outOfRange = 0;      ///< non-finite or out-of-range values
  std::uint64_t stale = 0;           ///< a state sequence not newer than the last one
  std::uint64_t floodDiscarded = 0;  ///< datagrams dropped undecoded because a tick's budget was spent
  std::uint64_t floodTicks = 0;      ///< ticks whose decode budget ran out
  std::uint64_t forcesSent = 0;      ///< force messages sent
  std::uint64_t sendErrors = 0;      ///< force messages the socket refused
};

class OscDevice final : public Device {
 public:
  /// A closed device; open() binds the socket.
  explicit OscDevice(const OscDeviceDef& def = {});
  /// Binds the socket (127.0.0.1:def.port).
  Status open() override;
  void close() override;
  bool connected() const override { return m_connected; }
  DeviceLimits limits() const override { return m_limits; }
  DeviceSample read(double nowS) override;
  void writeForce(const Vec3& forceDeviceN, double nowS) override;
  std::string name() const override { return "osc"; }

  /// The bound port (after open()).
  std::uint16_t port() const { return m_port.load(std::memory_order_relaxed); }
  /// The counters so far (any thread).
  OscStats stats() const;
  /// Blocks until a datagram is pending or timeoutMs passes (tools and tests only;
  /// never from the servo thread).
  bool waitForInput(int timeoutMs) const { return m_socket && m_socket->waitReadable(timeoutMs); }

 private:
  void handle(const OscMessage& message, const OscEndpoint& from, double nowS);
  void count(std::atomic<std::uint64_t>& counter) { counter.fetch_add(1, std::memory_order_relaxed); }

  OscDeviceDef m_def;
  std::optional<OscSocket> m_socket;
  std::atomic<std::uint16_t> m_port{0};
  DeviceLimits m_limits;
  DeviceSample m_sample;
  std::optional<OscEndpoint> m_peer;
  std::optional<std::int32_t> m_lastSequence;
  double m_lastStateS = 0.0;
  std::atomic<bool> m_connected{false};  // written by read() (servo thread), read by connected() from any thread
  std::vector<std::uint8_t> m_buffer;
  OscMessage m_message;
  std::atomic<std::uint64_t> m_packets{0}, m_accepted{0}, m_malformed{0}, m_wrongTypes{0}, m_unknown{0},
      m_outOfRange{0}, m_stale{0}, m_floodDiscarded{0}, m_floodTicks{0}, m_forcesSent{0}, m_sendErrors{0};
};

}  // namespace tako::haptics
