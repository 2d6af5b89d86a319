#pragma once
/// haptics/Exchange: the lock-free hand-off between the 1 kHz servo thread and the
/// simulation thread. Each direction is an atomic triple buffer of a plain struct:
/// the writer never waits, the reader always gets the latest complete value, and
/// neither side ever blocks the other (no mutex, no spin on the other side).

#include "tako/core/Math.h"

#include <atomic>
#include <cstdint>

namespace tako::haptics {

/// What the servo thread asks of the simulation: where the flyer's hand should be.
struct HandCommand {
  Vec3 targetWorldM = Vec3::Zero();       ///< hand target position, world frame (m)
  Vec3 velocityWorldMps = Vec3::Zero();   ///< hand velocity, world frame (m/s), already speed-clamped
  double reelRateMps = 0.0;               ///< line reel rate (m/s); + pays line out, − reels in
  std::uint32_t buttons = 0;              ///< device buttons (Button bits, Device.h)
  std::uint64_t sequence = 0;             ///< increases by one per servo tick; 0 = never published
  double timeS = 0.0;                     ///< servo clock time of the tick that made it (s)
};

/// What the simulation tells the servo thread after each step.
struct HandFeedback {
  double tensionN = 0.0;                   ///< string tension at the hand (N), ≥ 0
  Vec3 directionWorld = Vec3::Zero();      ///< unit vector from the hand toward the kite along the string, world frame
  double simTimeS = 0.0;                   ///< simulation time of the step (s)
  std::uint64_t sequence = 0;              ///< increases by one per published step; 0 = never published
};

/// Single-producer single-consumer triple buffer of a copyable struct. Exactly one
/// thread calls write() and exactly one thread calls read(); both are wait-free.
template <class T>
class TripleBuffer {
 public:
  /// Publishes a copy of `value` (producer thread only).
  void write(const T& value) {
    m_slots[m_writeIndex].value = value;
    // Release publishes the slot's contents; acquire takes back a slot the reader let go.
    const std::uint8_t previous = m_middle.exchange(static_cast<std::uint8_t>(m_writeIndex | kFresh), std::memory_order_acq_rel);
    m_writeIndex = previous & kIndexMask;
  }

  /// Copies the latest published value into `out` (consumer thread only). Returns
  /// true when a value newer than the previous read() was taken; `out` then holds
  /// it. When nothing new was published, `out` gets the last value read again
  /// (a default T before the first write).
  bool read(T& out) {
    bool fresh = false;
    if ((m_middle.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t previous = m_middle.exchange(m_readIndex, std::memory_order_acq_rel);
      m_readIndex = previous & kIndexMask;
      fresh = true;
    }
    out = m_slots[m_readIndex].value;
    return fresh;
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;
  struct alignas(64) Slot {
    T value{};
  };
  Slot m_slots[3];
  alignas(64) std::atomic<std::uint8_t> m_middle{1};
  alignas(64) std::uint8_t m_writeIndex = 0;  // producer-owned
  alignas(64) std::uint8_t m_readIndex = 2;   // consumer-owned
};

/// Both directions between one servo loop and the simulation. The servo thread
/// writes commands and reads feedback; the simulation thread does the opposite.
class HandExchange {
 public:
  /// Servo thread: publishes the hand command of this tick.
  void publishCommand(const HandCommand& command) { m_command.write(command); }
  /// Simulation thread: the latest hand command (sequence 0 until the first). Returns true when new.
  bool latestCommand(HandCommand& out) { return m_command.read(out); }
  /// Simulation thread: publishes the feedback of the step just taken.
  void publishFeedback(const HandFeedback& feedback) { m_feedback.write(feedback); }
  /// Servo thread: the latest feedback (sequence 0 until the first). Returns true when new.
  bool latestFeedback(HandFeedback& out) { return m_feedback.read(out); }

 private:
  TripleBuffer<HandCommand> m_command;
  TripleBuffer<HandFeedback> m_feedback;
};

}  // namespace tako::haptics
