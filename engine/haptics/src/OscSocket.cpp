#include "tako/haptics/OscSocket.h"

#include <lo/lo.h>

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace tako::haptics {

OscDecode decodeOsc(const std::uint8_t* data, std::size_t size, OscMessage& out) {
  out.path.clear();
  out.types.clear();
  out.args.clear();
  if (size >= 8 && std::memcmp(data, "#bundle", 8) == 0) return OscDecode::Bundle;
  // An OSC address starts with '/'; liblo only checks that it is a padded string, so an
  // empty or slash-less path passed as a message (found by fuzzing).
  if (size == 0 || data[0] != '/') return OscDecode::Malformed;
  // liblo validates the path, padding, type tags and argument sizes; it takes a
  // non-const pointer but does not write through it.
  int result = 0;
  lo_message m = lo_message_deserialise(const_cast<std::uint8_t*>(data), size, &result);
  if (m == nullptr || result != 0) {
    if (m != nullptr) lo_message_free(m);
    return OscDecode::Malformed;
  }
  // The path is the first OSC string of the packet, already validated above.
  out.path.assign(reinterpret_cast<const char*>(data), strnlen(reinterpret_cast<const char*>(data), size));
  const char* types = lo_message_get_types(m);
  out.types = types != nullptr ? types : "";
  lo_arg** argv = lo_message_get_argv(m);
  const int argc = lo_message_get_argc(m);
  out.args.resize(static_cast<std::size_t>(argc));
  for (int k = 0; k < argc; ++k) {
    OscArg& a = out.args[static_cast<std::size_t>(k)];
    a.type = out.types[static_cast<std::size_t>(k)];
    // liblo's argument pointers point into the packet, 4-byte aligned at best: copy
    // the bytes out rather than read through the 8-byte-aligned lo_arg union.
    const void* raw = argv[k];
    switch (a.type) {
      case 'i': std::memcpy(&a.i, raw, sizeof a.i); break;
      case 'f': std::memcpy(&a.f, raw, sizeof a.f); break;
      case 'd': std::memcpy(&a.d, raw, sizeof a.d); break;
      case 's': a.s = static_cast<const char*>(raw); break;
      default: break;
    }
  }
  lo_message_free(m);
  return OscDecode::Ok;
}

Result<std::vector<std::uint8_t>> encodeOsc(const OscMessage& message) {
  lo_message m = lo_message_new();
  if (m == nullptr) return makeError("", "", "liblo could not allocate a message");
  for (const OscArg& a : message.args) {
    int r = 0;
    switch (a.type) {
      case 'i': r = lo_message_add_int32(m, a.i); break;
      case 'f': r = lo_message_add_float(m, a.f); break;
      case 'd': r = lo_message_add_double(m, a.d); break;
      case 's': r = lo_message_add_string(m, a.s.c_str()); break;
      default: r = -1; break;
    }
    if (r != 0) {
      lo_message_free(m);
      return makeError("", message.path, std::string("cannot encode an OSC argument of type '") + a.type + "'");
    }
  }
  std::size_t size = lo_message_length(m, message.path.c_str());
  std::vector<std::uint8_t> bytes(size);
  void* written = lo_message_serialise(m, message.path.c_str(), bytes.data(), &size);
  lo_message_free(m);
  if (written == nullptr) return makeError("", message.path, "liblo could not serialise the message");
  bytes.resize(size);
  return bytes;
}

Result<OscSocket> OscSocket::bindLoopback(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return makeError("", "", std::string("cannot create a UDP socket: ") + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return makeError("", "", "cannot bind UDP 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t length = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &length);
  return OscSocket(fd, ntohs(addr.sin_port));
}

OscSocket::OscSocket(OscSocket&& other) noexcept : m_fd(other.m_fd), m_port(other.m_port) { other.m_fd = -1; }

OscSocket& OscSocket::operator=(OscSocket&& other) noexcept {
  if (this != &other) {
    if (m_fd >= 0) ::close(m_fd);
    m_fd = other.m_fd;
    m_port = other.m_port;
    other.m_fd = -1;
  }
  return *this;
}

OscSocket::~OscSocket() {
  if (m_fd >= 0) ::close(m_fd);
}

bool OscSocket::receive(std::vector<std::uint8_t>& data, OscEndpoint& from) {
  // 64 KiB holds any UDP datagram, so nothing is ever silently truncated.
  data.resize(65536);
  sockaddr_in addr{};
  socklen_t length = sizeof addr;
  const ssize_t n = ::recvfrom(m_fd, data.data(), data.size(), 0, reinterpret_cast<sockaddr*>(&addr), &length);
  if (n < 0) {
    data.clear();
    return false;
  }
  data.resize(static_cast<std::size_t>(n));
  from.address = ntohl(addr.sin_addr.s_addr);
  from.port = ntohs(addr.sin_port);
  return true;
}

bool OscSocket::waitReadable(int timeoutMs) const {
  pollfd p{m_fd, POLLIN, 0};
  return ::poll(&p, 1, timeoutMs) > 0 && (p.revents & POLLIN) != 0;
}

Status OscSocket::sendRaw(const OscEndpoint& to, const std::uint8_t* data, std::size_t size) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(to.port);
  addr.sin_addr.s_addr = htonl(to.address);
  const ssize_t n = ::sendto(m_fd, data, size, 0, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  if (n != static_cast<ssize_t>(size)) return makeError("", "", std::string("UDP send failed: ") + std::strerror(errno));
  return Status::success();
}

Status OscSocket::send(const OscEndpoint& to, const OscMessage& message) {
  auto bytes = encodeOsc(message);
  if (!bytes) return bytes.error();
  return sendRaw(to, bytes->data(), bytes->size());
}

}  // namespace tako::haptics
