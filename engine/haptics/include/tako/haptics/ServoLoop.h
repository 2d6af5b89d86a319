#pragma once
/// haptics/ServoLoop: the 1 kHz loop that reads a device, moves the flyer's hand
/// through the mapping, hands the target to the simulation, takes the latest
/// tension back and sends the shaped force. tick(nowS) is one iteration (tests drive
/// it with a fake clock); start() runs it on its own thread at the real rate. It
/// never waits for the simulation or the renderer.

#include "tako/core/Math.h"
#include "tako/core/Result.h"
#include "tako/haptics/Device.h"
#include "tako/haptics/Exchange.h"
#include "tako/haptics/ForceShaper.h"
#include "tako/haptics/Mapping.h"

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace tako::haptics {

/// Servo loop parameters.
struct ServoDef {
  double rateHz = 1000.0;          ///< servo rate (Hz)
  double maxHandSpeedMps = 10.0;   ///< the hand target moves at most this fast, world (m/s)
  double spinS = 0.0002;           ///< thread runner: sleep until this long before each deadline, then spin (s)
  /// Thread runner: 0 = normal scheduling; 1–99 = ask for SCHED_FIFO at this priority
  /// (Linux; needs CAP_SYS_NICE or an rtprio limit). Refusal is not an error: the loop
  /// runs with normal scheduling and realtimeActive() says so.
  int realtimePriority = 0;
  MappingDef mapping;
  ForceShapingDef shaping;
};

/// Checks a ServoDef and its parts.
Status validate(const ServoDef& def);

/// Counters, readable from any thread.
struct ServoStats {
  std::uint64_t ticks = 0;            ///< servo iterations run
  std::uint64_t speedClamps = 0;      ///< ticks in which the hand target was speed-limited
  std::uint64_t forceClamps = 0;      ///< device writes scaled back to the device maximum
  std::uint64_t nonFiniteForces = 0;  ///< device writes replaced by zero because they were not finite
  std::uint64_t nonFiniteFeedback = 0;///< feedback with a NaN or infinite tension or direction
  std::uint64_t watchdogTrips = 0;    ///< times the feedback watchdog zeroed the force
  std::uint64_t deadlineMisses = 0;   ///< thread runner: ticks that started a whole period late
};

/// One tick as seen from outside (for the HUD, the bench and tests).
struct ServoReport {
  double timeS = 0.0;                   ///< servo time of the tick (s)
  Vec3 forceDeviceN = Vec3::Zero();     ///< force sent to the device, device frame (N)
  Vec3 handTargetWorldM = Vec3::Zero(); ///< hand target published, world (m)
  std::uint64_t feedbackSequence = 0;   ///< sequence of the feedback the force came from
  std::uint64_t commandSequence = 0;    ///< sequence of the command published
  ShaperState shaper = ShaperState::NoFeedback;
};

class ServoLoop {
 public:
  /// The loop borrows the device and the exchange; both must outlive it. `def` must
  /// pass validate(). The device must already be open.
  ServoLoop(Device& device, HandExchange& exchange, const ServoDef& def);
  ~ServoLoop();
  ServoLoop(const ServoLoop&) = delete;
  ServoLoop& operator=(const ServoLoop&) = delete;

  /// One servo iteration at servo time nowS (s, any monotonic clock).
  void tick(double nowS);

  /// Runs tick() on its own thread at def.rateHz with the steady clock (absolute
  /// deadlines: sleep, then spin for the last spinS). Error if already running.
  Status start();
  /// Stops the thread (if any), then sends a zero force. Idempotent.
  void stop();
  /// True while the thread runner runs.
  bool running() const { return m_running.load(std::memory_order_acquire); }
  /// True when the thread runner got the real-time scheduling it asked for.
  bool realtimeActive() const { return m_realtime.load(std::memory_order_acquire); }

  /// Keeps the servo time of the next `capacity` ticks (preallocated; for the bench).
  /// Call before start(); read with tickTimes() after stop().
  void recordTickTimes(std::size_t capacity);
  /// The recorded tick times (servo clock, s).
  const std::vector<double>& tickTimes() const { return m_tickTimes; }

  /// The latest tick (consumer: one thread other than the servo thread).
  bool latestReport(ServoReport& out) { return m_report.read(out); }
  /// The counters so far (any thread).
  ServoStats stats() const;
  /// Re-centres the mapping (servo thread or while stopped).
  void recentre() { m_mapping.recentre(); }
  /// The steady clock in seconds, the time base the thread runner passes to tick().
  static double steadyNowS();

 private:
  void run();
  void sendForce(const Vec3& forceDeviceN, double nowS);

  Device& m_device;
  HandExchange& m_exchange;
  ServoDef m_def;
  WorkspaceMapping m_mapping;
  ForceShaper m_shaper;
  HandFeedback m_feedback;
  std::uint64_t m_lastFeedbackSequence = 0;
  std::uint64_t m_commandSequence = 0;
  Vec3 m_handWorldM;
  double m_lastTickS = 0.0;
  bool m_hasTick = false;
  Vec3 m_lastForceDeviceN = Vec3::Zero();

  TripleBuffer<ServoReport> m_report;
  std::vector<double> m_tickTimes;
  std::atomic<std::uint64_t> m_ticks{0}, m_speedClamps{0}, m_forceClamps{0}, m_nonFiniteForces{0},
      m_deadlineMisses{0}, m_nonFiniteFeedback{0}, m_watchdogTrips{0};
  std::atomic<bool> m_running{false};
  std::atomic<bool> m_realtime{false};
  std::atomic<bool> m_stopRequested{false};
  std::thread m_thread;
};

}  // namespace tako::haptics
