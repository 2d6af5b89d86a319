#pragma once
/// haptics/Replay: record a device stream (every sample the servo loop read, with
/// its servo time) to a file, and replay it exactly — the same samples at the same
/// times, so a replayed run gives the same hand trajectory bit for bit.

#include "tako/haptics/Device.h"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tako::haptics {

/// One recorded read().
struct StreamRecord {
  double timeS = 0.0;   ///< servo time of the read (s)
  DeviceSample sample;  ///< what the device returned, device frame
  bool connected = false; ///< what connected() said right after that read
};

/// A recorded stream.
struct DeviceStream {
  DeviceLimits limits;               ///< the recorded device's limits
  std::vector<StreamRecord> records; ///< in reading order
};

/// Writes a stream as a little-endian binary file (docs/haptics.md, "Replay files"):
/// doubles are stored as their exact bits.
Status writeStream(const std::filesystem::path& path, const DeviceStream& stream);
/// Reads a stream file; errors name the file and what was wrong (magic, version, truncation, non-finite values).
Result<DeviceStream> readStream(const std::filesystem::path& path);

/// Wraps a device and records every read (call from the servo thread, like the device).
class RecordingDevice final : public Device {
 public:
  /// `inner` must outlive this. `reserveRecords` preallocates so recording does not
  /// allocate in the servo loop until that many reads.
  explicit RecordingDevice(Device& inner, std::size_t reserveRecords = 0);
  Status open() override { return m_inner.open(); }
  void close() override { m_inner.close(); }
  bool connected() const override { return m_inner.connected(); }
  DeviceLimits limits() const override { return m_inner.limits(); }
  DeviceSample read(double nowS) override;
  void writeForce(const Vec3& forceDeviceN, double nowS) override { m_inner.writeForce(forceDeviceN, nowS); }
  std::string name() const override { return "record(" + m_inner.name() + ")"; }
  /// What has been recorded so far (read it when the servo loop is not running).
  const DeviceStream& stream() const { return m_stream; }

 private:
  Device& m_inner;
  DeviceStream m_stream;
};

/// Plays a recorded stream: the n-th read() returns the n-th record, whatever the
/// time; drive the servo with nextTimeS() to reproduce the recorded run exactly.
/// After the last record it reports unplugged.
class ReplayDevice final : public Device {
 public:
  /// A closed device over `stream`; open() rewinds it.
  explicit ReplayDevice(DeviceStream stream);
  Status open() override;
  void close() override { m_open = false; }
  bool connected() const override { return m_open && m_connected; }
  DeviceLimits limits() const override { return m_stream.limits; }
  DeviceSample read(double nowS) override;
  void writeForce(const Vec3& forceDeviceN, double nowS) override;
  std::string name() const override { return "replay"; }

  /// True while records remain.
  bool hasNext() const { return m_next < m_stream.records.size(); }
  /// The servo time at which the next record was read (s); only when hasNext().
  double nextTimeS() const { return m_stream.records[m_next].timeS; }
  /// The last force written, device frame (N).
  const Vec3& lastForceN() const { return m_lastForceN; }

 private:
  DeviceStream m_stream;
  std::size_t m_next = 0;
  bool m_open = false;
  std::atomic<bool> m_connected{false};  // written by read() (servo thread), read by connected() from any thread
  Vec3 m_lastForceN = Vec3::Zero();
};

}  // namespace tako::haptics
