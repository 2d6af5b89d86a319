#pragma once
// game/SimRunner: the simulation on its own thread at its fixed step, paced to real
// time and never blocked by the renderer or the servo loop. Each step it takes the
// latest hand command from the servo loop, steps the world, sends the tension back
// and publishes a snapshot through a triple buffer for the renderer.
// StepPacer is its clock logic, apart so tests can drive it with made-up times.

#include "tako/haptics/Exchange.h"
#include "tako/sim/World.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

namespace tako::game {

/// Real-time pacing of fixed steps. The thread wakes at each step's deadline; a wake
/// that finds more than one step due ran late: the extra steps run back to back
/// ("doubled"); beyond maxCatchUpSteps they are skipped ("dropped": the simulation
/// falls behind the wall clock instead of spiralling).
class StepPacer {
 public:
  explicit StepPacer(double dtS, int maxCatchUpSteps = 50);
  /// Steps to run at wall time nowS (s, any monotonic clock), counting doubles and drops.
  int due(double nowS);
  /// Restarts the schedule at nowS (after a pause or a reset): nothing is owed.
  void rebase(double nowS);
  /// When the next step is due (s, same clock).
  double nextDeadlineS() const;
  std::uint64_t stepsPaced() const { return m_steps; }
  std::uint64_t doubled() const { return m_doubled; }
  std::uint64_t dropped() const { return m_dropped; }

 private:
  double m_dtS;
  int m_max;
  double m_baseS = 0.0;
  std::uint64_t m_steps = 0;  // steps scheduled since the base
  std::uint64_t m_doubled = 0, m_dropped = 0;
  bool m_started = false;
};

/// What the simulation thread reports (any thread may read it).
struct SimStats {
  std::uint64_t steps = 0;       ///< steps taken
  std::uint64_t doubled = 0;     ///< steps run late, back to back with another (StepPacer)
  std::uint64_t dropped = 0;     ///< steps skipped because the thread fell too far behind
  double stepUs = 0.0;           ///< mean wall time of one step over the last ~1000 (µs)
  double simTimeS = 0.0;
  bool paused = false;
  bool realtime = false;         ///< the thread got real-time (SCHED_FIFO) scheduling
  sim::RunStatus status = sim::RunStatus::Ok;
};

class SimRunner {
 public:
  /// `exchange` (may be null) connects the servo loop: its commands move kite 0's hand.
  SimRunner(std::unique_ptr<sim::World> world, haptics::HandExchange* exchange);
  ~SimRunner();
  SimRunner(const SimRunner&) = delete;
  SimRunner& operator=(const SimRunner&) = delete;

  /// Runs the thread (real time). Without start(), advance() steps on the caller's thread.
  /// `realtimePriority` 1–99 asks for SCHED_FIFO (needs CAP_SYS_NICE); 0 = normal.
  void start(int realtimePriority = 0);
  void stop();
  /// Lockstep mode (no thread): `steps` steps now, each with input and a snapshot.
  void advance(int steps);

  void setPaused(bool paused);
  bool paused() const { return m_paused.load(); }
  /// While paused: one step at the next chance.
  void requestSingleStep() { m_singleSteps.fetch_add(1); }
  /// Replaces the world at the next step boundary (reset, a new kite or environment).
  void replaceWorld(std::unique_ptr<sim::World> world);
  /// Per-element aero and the wind grid in the snapshots (the overlays that need them).
  void setSnapshotOptions(bool elements, bool wind);

  /// The latest snapshot; true when it is newer than the last one read.
  bool latest(sim::WorldSnapshot& out) { return m_snapshots.read(out); }
  SimStats stats() const;
  /// The simulation step (s).
  double dtS() const { return m_dtS; }

 private:
  void run();
  void stepOnce();
  void takePendingWorld();

  std::unique_ptr<sim::World> m_world;
  haptics::HandExchange* m_exchange;
  double m_dtS;
  haptics::TripleBuffer<sim::WorldSnapshot> m_snapshots;
  sim::WorldSnapshot m_scratch;
  std::shared_ptr<const fluid::WindSnapshot> m_lastWind;
  std::uint64_t m_feedbackSequence = 0;
  std::uint64_t m_lastCommandSequence = 0;
  std::mutex m_pendingMutex;  // guards m_pending only; held for a pointer swap
  std::unique_ptr<sim::World> m_pending;
  std::atomic<bool> m_hasPending{false};
  std::atomic<bool> m_running{false}, m_stop{false}, m_paused{false};
  std::atomic<int> m_singleSteps{0};
  std::atomic<bool> m_wantElements{false}, m_wantWind{false};
  std::atomic<std::uint64_t> m_steps{0}, m_doubled{0}, m_dropped{0};
  std::atomic<double> m_stepUs{0.0}, m_simTimeS{0.0};
  std::atomic<int> m_status{0};
  int m_realtimePriority = 0;
  std::atomic<bool> m_realtime{false};
  std::thread m_thread;
};

}  // namespace tako::game
