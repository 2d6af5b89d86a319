#pragma once
// game/SimRunner: the simulation on its own thread at its fixed step, paced to real
// time and never blocked by the renderer or the servo loops. Each step it takes the
// latest hand command from each servo loop, steps the simulation, sends each hand its
// kite's tension back and publishes a snapshot through a triple buffer for the renderer.
// What it steps is a Simulation: a bare World (free flight) or a kenka-dako Match,
// behind one interface, so pacing, buffers, pause and reset are the same code for both;
// a match also publishes its state (statuses, events, winner) for the HUD.
// StepPacer is its clock logic, apart so tests can drive it with made-up times.

#include "tako/haptics/Exchange.h"
#include "tako/sim/Match.h"
#include "tako/sim/World.h"

#include <vector>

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

/// What the runner steps: a bare World or a Match (which steps its own World, flies its
/// AI kites and applies the rules). A finished match's world keeps stepping with every
/// hand held where it was, so the kites fly on (and a cut one sails away) behind the
/// results; the match itself, its events and its winner no longer change.
class Simulation {
 public:
  explicit Simulation(std::unique_ptr<sim::World> world);
  explicit Simulation(std::unique_ptr<sim::Match> match);
  sim::World& world() { return m_match ? m_match->world() : *m_world; }
  const sim::World& world() const { return m_match ? m_match->world() : *m_world; }
  /// Null in free flight.
  sim::Match* match() { return m_match.get(); }
  const sim::Match* match() const { return m_match.get(); }
  /// One fixed step (the match's while it plays, then the world's).
  sim::RunStatus step();
  /// A live hand for kite i: relative to the flyer's standing point (m, world axes) and a
  /// reel rate (m/s). In a match only player kites take it (AI kites fly themselves).
  void setHandInput(std::size_t kite, const Vec3& handFromFlyerM, double reelRateMps);

 private:
  std::unique_ptr<sim::World> m_world;
  std::unique_ptr<sim::Match> m_match;
};

/// A servo loop's link to one kite: its commands move that kite's hand, and it gets that
/// kite's tension back.
struct HandLink {
  std::size_t kite = 0;
  haptics::HandExchange* exchange = nullptr;
};

/// A match as the HUD sees it, published after each step (active = false in free flight).
struct MatchState {
  bool active = false;
  std::vector<sim::MatchKiteStatus> kites;  ///< per kite, in match order
  std::vector<sim::MatchEvent> events;      ///< every event so far, oldest first
  bool finished = false;
  int winner = -1;                          ///< kite index, −1 while playing or for a draw
  double timeS = 0.0;                       ///< simulated time of the step (s)
  double timeLimitS = 0.0;                  ///< the match's time limit (s)
  std::uint64_t steps = 0;                  ///< world steps taken
  /// World::stateHash() at the step the match finished (0 before): the same number
  /// sim::runMatch reports for the same match and inputs.
  std::uint64_t finishStateHash = 0;
  double finishTimeS = 0.0;                 ///< when it finished (s)
};

class SimRunner {
 public:
  /// `exchange` (may be null) connects the servo loop: its commands move kite 0's hand.
  SimRunner(std::unique_ptr<sim::World> world, haptics::HandExchange* exchange);
  /// Steps `simulation` (a world or a match); each link connects one servo loop to one
  /// kite's hand. The exchanges must outlive the runner.
  SimRunner(Simulation simulation, std::vector<HandLink> links);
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
  /// Replaces what is stepped (a new match, a replay) the same way; the links stay.
  void replace(Simulation simulation);
  /// Per-element aero and the wind grid in the snapshots (the overlays that need them).
  void setSnapshotOptions(bool elements, bool wind);

  /// The latest snapshot; true when it is newer than the last one read.
  bool latest(sim::WorldSnapshot& out) { return m_snapshots.read(out); }
  /// The latest match state (inactive in free flight); true when newer than the last read.
  bool latestMatch(MatchState& out) { return m_matchStates.read(out); }
  SimStats stats() const;
  /// The simulation step (s).
  double dtS() const { return m_dtS; }

 private:
  void run();
  void stepOnce();
  void takePendingWorld();
  void publish();
  void publishMatch();

  std::unique_ptr<Simulation> m_sim;
  std::vector<HandLink> m_links;
  std::vector<std::uint64_t> m_feedbackSequences;  // per link
  double m_dtS;
  haptics::TripleBuffer<sim::WorldSnapshot> m_snapshots;
  haptics::TripleBuffer<MatchState> m_matchStates;
  sim::WorldSnapshot m_scratch;
  MatchState m_matchScratch;
  std::shared_ptr<const fluid::WindSnapshot> m_lastWind;
  std::mutex m_pendingMutex;  // guards m_pending only; held for a pointer swap
  std::unique_ptr<Simulation> m_pending;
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
