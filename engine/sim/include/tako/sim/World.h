#pragma once
/// sim/World: the one place that composes the engine's modules into one fixed
/// simulation step (docs/DESIGN.md, "One simulation step"):
///   hand input → wind substep → per-kite wind sampling and aero → rope drag →
///   Bullet step and extension limit (physics) → frame deflection → samples, checks.
/// It is deterministic: the same WorldDef and inputs give the same state hash on the
/// same binary. It reads no files: assets resolves a scenario into a WorldDef.

#include "tako/aero/Coefficients.h"
#include "tako/aero/KiteDef.h"
#include "tako/core/Heightfield.h"
#include "tako/core/Result.h"
#include "tako/core/Rng.h"
#include "tako/core/StateHash.h"
#include "tako/fluid/EnvironmentDef.h"
#include "tako/sim/FlightStats.h"
#include "tako/sim/Scenario.h"
#include "tako/sim/Snapshot.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tako::sim {

/// Everything a world is built from, with every name already resolved.
struct WorldDef {
  ScenarioDef scenario;
  fluid::EnvironmentDef environment;   ///< with the scenario's wind overrides applied
  Heightfield terrain;                 ///< the environment's ground
  std::vector<aero::KiteDef> kites;    ///< one per scenario.kites, in order
  std::vector<std::string> kiteNames;  ///< content names ("inline" for inline kites)
  aero::CoefficientTables tables;
  /// A global coefficient model that replaces each kite file's (nullopt: each kite's own).
  std::optional<aero::CoefficientModel> coefficientModel;
  double gravityMps2 = 9.81;           ///< (m/s²), along −Y, for rigid and soft bodies alike
  double airDensityKgM3 = 1.225;       ///< (kg/m³)
  /// The wind: the stable-fluids grid (true) or the grid-free log-law profile with the
  /// same gusts (false; for tests that need a wind with no numerical structure).
  bool windGrid = true;
  /// Segments per string; 0 chooses ~0.5 m segments (10 to 120 of them).
  int stringSegments = 0;
  /// Per kite (empty: the physics defaults): how its line wears others and is worn
  /// (kenka-dako; sim/Match.h's LineMaterial fills these from a match's line types).
  std::vector<LineWearDef> lineWear;
  /// String–string and kite–string contact between kites (runs only with two kites or more).
  bool stringContact = true;
};

/// One kite's fighting state after the last step (kenka-dako).
struct KiteCombat {
  bool cut = false;                  ///< its string has parted
  double cutAtS = -1.0;              ///< when (s), −1 if not
  int cutBy = -1;                    ///< whose string sawed it through (kite index), −1 if none or not cut
  Vec3 cutPointWorldM = Vec3::Zero();  ///< where it parted (m, world)
  double lineWearFraction = 0.0;     ///< the most worn segment's wear / its strength (–, 0–1)
  bool inGroundContact = false;      ///< the kite's body touches the ground this step
  int contacts = 0;                  ///< string contacts this step involving its string
  double contactForceN = 0.0;        ///< the largest of their normal forces this step (N)
};

/// How a run is going.
enum class RunStatus { Ok, NaN, Diverged };
const char* runStatusName(RunStatus status);

/// What one step cost, split by stage (s), summed since the world was built.
struct StepCosts {
  double windS = 0.0, aeroS = 0.0, ropeDragS = 0.0, physicsS = 0.0, otherS = 0.0;
  std::uint64_t steps = 0, windSteps = 0;
};

class World {
 public:
  /// Builds the world. Errors name what could not be built and where it came from.
  static Result<std::unique_ptr<World>> create(const WorldDef& def);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances one fixed step of scenario().dtS.
  RunStatus step();

  /// Overrides kite i's scripted hand for the next steps: a hand target relative to
  /// the flyer's standing point (m, world axes) and a reel rate (m/s, + pays out).
  /// Used by live input (the game, haptics); a scenario's controls apply when unset.
  void setHandInput(std::size_t kite, const Vec3& handFromFlyerM, double reelRateMps);
  void clearHandInput(std::size_t kite);

  double timeS() const { return m_timeS; }
  std::uint64_t steps() const { return m_steps; }
  RunStatus status() const { return m_status; }
  /// Why the status is not Ok (empty when it is).
  const std::string& statusMessage() const { return m_statusMessage; }
  const ScenarioDef& scenario() const { return m_def.scenario; }
  const WorldDef& def() const { return m_def; }

  std::size_t kiteCount() const { return m_kiteSamples.size(); }
  /// This step's measurements of kite i.
  const KiteSample& kiteSample(std::size_t i) const { return m_kiteSamples[i]; }
  /// The kite's content name (or "inline").
  const std::string& kiteName(std::size_t i) const { return m_def.kiteNames[i]; }
  /// Mean wind direction (horizontal unit vector, world).
  Vec3 meanWindDirection() const { return m_meanWindDir; }
  /// Where the flyer stands (m, world; on the ground).
  Vec3 flyerPositionM() const { return m_flyerM; }
  /// The wind (m/s, world) at a point (m, world).
  Vec3 windAt(const Vec3& pointWorldM) const;

  /// Per-stage wall time, summed while measuring is on (off by default: it reads the
  /// clock ten times a step). Steps are counted either way.
  const StepCosts& costs() const { return m_costs; }
  void setMeasureCosts(bool on) { m_measureCosts = on; }
  /// Hash of the full simulation state (wind, bodies, ropes, wear, time).
  std::uint64_t stateHash() const;

  /// Kite i's fighting state (cut, wear, contacts) after the last step.
  KiteCombat combat(std::size_t kite) const;
  /// Whether kite a's string touches kite b's string this step (either way round).
  bool stringsTouch(std::size_t a, std::size_t b) const;
  /// Where a's string touches b's this step (m, world) and the unit normal from b's
  /// string toward a's; false (outputs untouched) if they do not touch.
  bool stringContact(std::size_t a, std::size_t b, Vec3& pointWorldM, Vec3& normalTowardA) const;
  /// Cuts kite i's string now at `fractionFromHand` (0–1) of its length, as if sawn
  /// through (for tests and scripted events; a match cuts only by contact).
  Status cutString(std::size_t kite, double fractionFromHand);

  /// Copies this step's viewable state into `out`, reusing its storage. Does not change
  /// the simulation (the state hash is the same before and after).
  void snapshot(WorldSnapshot& out, const SnapshotOptions& options = {}) const;

  struct Impl;

 private:
  explicit World(const WorldDef& def);
  /// Fills this step's samples; after a step also bends the frames under the line's pull (Eq. 6).
  void refreshSamples(bool updateDeflection = false);
  /// Picks up strings the physics cut in the last step.
  void noteCuts();

  WorldDef m_def;
  std::unique_ptr<Impl> m_impl;
  double m_timeS = 0.0;
  std::uint64_t m_steps = 0;
  RunStatus m_status = RunStatus::Ok;
  std::string m_statusMessage;
  Vec3 m_meanWindDir = Vec3::UnitX();
  Vec3 m_flyerM = Vec3::Zero();
  std::vector<KiteSample> m_kiteSamples;
  StepCosts m_costs;
  bool m_measureCosts = false;
};

}  // namespace tako::sim
