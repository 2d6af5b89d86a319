#pragma once
/// haptics/OscSocket: OSC messages over a UDP socket bound to 127.0.0.1 only.
/// liblo does the OSC encoding and decoding (lo_message_serialise/deserialise);
/// the socket is our own so it binds to loopback (liblo 0.31 binds every address),
/// never blocks, tells each datagram's sender, and lets the caller bound the work
/// done per servo tick. Used by OscDevice and by tools/haptic-sim.

#include "tako/core/Result.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tako::haptics {

/// One OSC argument. Only the field of its type is meaningful.
struct OscArg {
  char type = 'i';       ///< 'i' int32, 'f' float32, 'd' float64, 's' string
  std::int32_t i = 0;
  float f = 0.0f;
  double d = 0.0;
  std::string s;

  static OscArg int32(std::int32_t v) { OscArg a; a.type = 'i'; a.i = v; return a; }
  static OscArg float32(float v) { OscArg a; a.type = 'f'; a.f = v; return a; }
};

/// A decoded OSC message.
struct OscMessage {
  std::string path;            ///< address pattern, e.g. "/tako/device/state"
  std::string types;           ///< type tags without the leading ',', e.g. "iffffffif"
  std::vector<OscArg> args;    ///< one per type tag
};

/// What decoding a datagram gave.
enum class OscDecode {
  Ok,         ///< a message with argument types this decoder supports (i f d s, and others as type only)
  Malformed,  ///< not a valid OSC message (bad path, padding, type tags or sizes)
  Bundle,     ///< an OSC bundle ("#bundle"): not accepted by this protocol
};

/// Decodes one datagram with liblo. Arguments of types other than i f d s keep their
/// type tag only.
OscDecode decodeOsc(const std::uint8_t* data, std::size_t size, OscMessage& out);
/// Encodes a message with liblo (types i f d s). Error on an unsupported type.
Result<std::vector<std::uint8_t>> encodeOsc(const OscMessage& message);

/// A UDP endpoint: IPv4 address and port, both in host byte order.
struct OscEndpoint {
  std::uint32_t address = 0x7F000001u;  ///< 127.0.0.1
  std::uint16_t port = 0;
  bool operator==(const OscEndpoint&) const = default;
};

/// A non-blocking UDP socket bound to 127.0.0.1. Move-only; closes on destruction.
class OscSocket {
 public:
  /// Binds 127.0.0.1:port; port 0 lets the system choose a free one (tests use it
  /// so parallel runs never collide).
  static Result<OscSocket> bindLoopback(std::uint16_t port = 0);
  /// Moves the socket; `other` is left closed.
  OscSocket(OscSocket&& other) noexcept;
  OscSocket& operator=(OscSocket&& other) noexcept;
  OscSocket(const OscSocket&) = delete;
  OscSocket& operator=(const OscSocket&) = delete;
  ~OscSocket();

  /// The bound port (host order).
  std::uint16_t port() const { return m_port; }
  /// Takes one pending datagram into `data` (resized to its length) and its sender.
  /// Returns false at once when none is pending.
  bool receive(std::vector<std::uint8_t>& data, OscEndpoint& from);
  /// Blocks until a datagram is pending or timeoutMs passes; true when one is.
  /// For tools and tests only: never call it from a servo thread.
  bool waitReadable(int timeoutMs) const;
  /// Sends raw bytes.
  Status sendRaw(const OscEndpoint& to, const std::uint8_t* data, std::size_t size);
  /// Encodes and sends one message.
  Status send(const OscEndpoint& to, const OscMessage& message);

 private:
  OscSocket(int fd, std::uint16_t port) : m_fd(fd), m_port(port) {}
  int m_fd = -1;
  std::uint16_t m_port = 0;
};

}  // namespace tako::haptics
