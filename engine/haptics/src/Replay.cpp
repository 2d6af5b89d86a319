#include "tako/haptics/Replay.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

namespace tako::haptics {

namespace {

// "TAKOHAP" + format version byte; then little-endian fields (docs/haptics.md).
constexpr char kMagic[8] = {'T', 'A', 'K', 'O', 'H', 'A', 'P', '1'};
constexpr std::size_t kHeaderBytes = 8 + 3 * 8 + 8;
constexpr std::size_t kRecordBytes = 8 + 3 * 8 + 3 * 8 + 4 + 8 + 4;

void putU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}
void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}
// Exact bits, so a replay reproduces every double, NaN payloads included.
void putF64(std::vector<std::uint8_t>& out, double v) { putU64(out, std::bit_cast<std::uint64_t>(v)); }
void putVec(std::vector<std::uint8_t>& out, const Vec3& v) {
  for (int k = 0; k < 3; ++k) putF64(out, v[k]);
}

struct Cursor {
  const std::uint8_t* p;
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(p[k]) << (8 * k);
    p += 8;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[k]) << (8 * k);
    p += 4;
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  Vec3 vec() {
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = f64();
    return v;
  }
};

}  // namespace

Status writeStream(const std::filesystem::path& path, const DeviceStream& stream) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(kHeaderBytes + stream.records.size() * kRecordBytes);
  bytes.insert(bytes.end(), std::begin(kMagic), std::end(kMagic));
  putF64(bytes, stream.limits.workspaceRadiusM);
  putF64(bytes, stream.limits.maxForceN);
  putF64(bytes, stream.limits.stiffnessNpm);
  putU64(bytes, stream.records.size());
  for (const StreamRecord& r : stream.records) {
    putF64(bytes, r.timeS);
    putVec(bytes, r.sample.positionM);
    putVec(bytes, r.sample.velocityMps);
    putU32(bytes, r.sample.buttons);
    putF64(bytes, r.sample.reelRateMps);
    putU32(bytes, (r.sample.valid ? 1u : 0u) | (r.connected ? 2u : 0u));
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return makeError(path.string(), "", "cannot open for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) return makeError(path.string(), "", "write failed");
  return Status::success();
}

Result<DeviceStream> readStream(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path.string(), "", "cannot open the replay file");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, 7) != 0) {
    return makeError(path.string(), "", "not a Tako device stream (expected the magic \"TAKOHAP1\")");
  }
  if (bytes[7] != static_cast<std::uint8_t>(kMagic[7])) return makeError(path.string(), "", "unsupported device stream version");
  Cursor c{bytes.data() + 8};
  DeviceStream stream;
  stream.limits.workspaceRadiusM = c.f64();
  stream.limits.maxForceN = c.f64();
  stream.limits.stiffnessNpm = c.f64();
  const std::uint64_t count = c.u64();
  if (count > (bytes.size() - kHeaderBytes) / kRecordBytes || bytes.size() != kHeaderBytes + count * kRecordBytes) {
    return makeError(path.string(), "", "truncated or oversized: the header says " + std::to_string(count) + " records");
  }
  if (!(stream.limits.workspaceRadiusM > 0.0) || !(stream.limits.maxForceN > 0.0) || !(stream.limits.stiffnessNpm > 0.0) ||
      !std::isfinite(stream.limits.workspaceRadiusM + stream.limits.maxForceN + stream.limits.stiffnessNpm)) {
    return makeError(path.string(), "limits", "expected finite positive device limits");
  }
  stream.records.resize(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    StreamRecord& r = stream.records[i];
    r.timeS = c.f64();
    r.sample.positionM = c.vec();
    r.sample.velocityMps = c.vec();
    r.sample.buttons = c.u32();
    r.sample.reelRateMps = c.f64();
    const std::uint32_t flags = c.u32();
    r.sample.valid = (flags & 1u) != 0;
    r.connected = (flags & 2u) != 0;
    if (!std::isfinite(r.timeS) || (i > 0 && r.timeS < stream.records[i - 1].timeS)) {
      return makeError(path.string(), "records[" + std::to_string(i) + "].time_s", "expected finite, non-decreasing times");
    }
  }
  return stream;
}

RecordingDevice::RecordingDevice(Device& inner, std::size_t reserveRecords) : m_inner(inner) {
  m_stream.records.reserve(reserveRecords);
}

DeviceSample RecordingDevice::read(double nowS) {
  const DeviceSample sample = m_inner.read(nowS);
  if (m_stream.records.empty()) m_stream.limits = m_inner.limits();
  m_stream.records.push_back(StreamRecord{nowS, sample, m_inner.connected()});
  return sample;
}

ReplayDevice::ReplayDevice(DeviceStream stream) : m_stream(std::move(stream)) {}

Status ReplayDevice::open() {
  m_open = true;
  m_next = 0;
  m_connected = false;
  return Status::success();
}

DeviceSample ReplayDevice::read(double) {
  if (!m_open || !hasNext()) {
    m_connected = false;
    return {};
  }
  const StreamRecord& r = m_stream.records[m_next++];
  m_connected = r.connected;
  return r.sample;
}

void ReplayDevice::writeForce(const Vec3& forceDeviceN, double) { m_lastForceN = forceDeviceN; }

}  // namespace tako::haptics
