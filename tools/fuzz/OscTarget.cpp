// The OSC target: datagrams decoded directly and through a live OscDevice on loopback.

#include "FuzzTargets.h"

#include "tako/haptics/OscDevice.h"
#include "tako/haptics/OscSocket.h"

#include <cmath>
#include <optional>
#include <vector>

namespace tako::fuzz {
namespace {

struct Loopback {
  haptics::OscDeviceDef def;
  haptics::OscDevice device;
  std::optional<haptics::OscSocket> bridge;
  double nowS = 0.0;
  std::vector<std::uint8_t> reply;
  Loopback() : device(def) {
    TAKO_FUZZ_CHECK(device.open().ok());
    auto s = haptics::OscSocket::bindLoopback(0);
    TAKO_FUZZ_CHECK(s.ok());
    bridge.emplace(std::move(*s));
  }
};

Loopback& loopback() {
  static Loopback l;
  return l;
}

void checkDecoded(const std::uint8_t* data, std::size_t size) {
  haptics::OscMessage m;
  if (haptics::decodeOsc(data, size, m) != haptics::OscDecode::Ok) return;
  // One argument per type tag, each typed as its tag says.
  TAKO_FUZZ_CHECK(m.args.size() == m.types.size());
  for (std::size_t i = 0; i < m.args.size(); ++i) TAKO_FUZZ_CHECK(m.args[i].type == m.types[i]);
  // An address is a '/'-led string inside the datagram.
  TAKO_FUZZ_CHECK(!m.path.empty() && m.path.front() == '/' && m.path.size() <= size);
}

}  // namespace

int oscMessages(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Loopback& l = loopback();
  const std::size_t parts = 1 + data[0] % 4;
  const std::uint8_t* body = data + 1;
  const std::size_t bodySize = size - 1;
  checkDecoded(body, bodySize);
  const std::size_t partSize = bodySize / parts;
  for (std::size_t p = 0; p < parts; ++p) {
    const std::uint8_t* part = body + p * partSize;
    const std::size_t n = p + 1 == parts ? bodySize - p * partSize : partSize;
    if (parts > 1) checkDecoded(part, n);
    // UDP carries at most 65507 bytes; larger inputs go through the decoder only.
    if (n <= 65507) (void)l.bridge->sendRaw({0x7F000001u, l.device.port()}, part, n);
    l.nowS += 0.001;
    const haptics::DeviceSample s = l.device.read(l.nowS);
    // Whatever arrives: a finite sample inside the configured ranges, and limits a
    // bridge may lower but never raise.
    TAKO_FUZZ_CHECK(allFinite(s.positionM) && allFinite(s.velocityMps) && std::isfinite(s.reelRateMps));
    TAKO_FUZZ_CHECK(s.positionM.cwiseAbs().maxCoeff() <= l.def.maxPositionM);
    TAKO_FUZZ_CHECK(s.velocityMps.norm() <= l.def.maxSpeedMps && std::abs(s.reelRateMps) <= l.def.maxReelRateMps);
    const haptics::DeviceLimits lim = l.device.limits();
    TAKO_FUZZ_CHECK(std::isfinite(lim.maxForceN) && lim.maxForceN > 0.0 && lim.maxForceN <= l.def.limits.maxForceN);
    TAKO_FUZZ_CHECK(std::isfinite(lim.workspaceRadiusM) && lim.workspaceRadiusM > 0.0 &&
                    std::isfinite(lim.stiffnessNpm));
    // The device answers with a force; the force path must never choke on what it read.
    l.device.writeForce(Vec3(0.1, -0.2, 0.3), l.nowS);
  }
  // Drain what the device sent back, so the bridge's socket buffer never fills up.
  haptics::OscEndpoint from;
  while (l.bridge->receive(l.reply, from)) {
  }
  return 0;
}

}  // namespace tako::fuzz
