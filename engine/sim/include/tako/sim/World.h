#pragma once
/// sim/World: the one place that composes the engine's modules into one fixed
/// simulation step (docs/DESIGN.md, "One simulation step"). It is deterministic:
/// the same scenario and inputs give the same state hash on the same binary.

#include "tako/core/Result.h"
#include "tako/core/Rng.h"
#include "tako/core/StateHash.h"
#include "tako/sim/FlightStats.h"
#include "tako/sim/Scenario.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tako::sim {

/// How a run is going.
enum class RunStatus { Ok, NaN, Diverged };
const char* runStatusName(RunStatus status);

class World {
 public:
  /// Builds the world of a scenario. Errors name what could not be built.
  static Result<std::unique_ptr<World>> create(const ScenarioDef& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances one fixed step of scenario().dtS.
  RunStatus step();

  double timeS() const { return m_timeS; }
  std::uint64_t steps() const { return m_steps; }
  RunStatus status() const { return m_status; }
  /// Why the status is not Ok (empty when it is).
  const std::string& statusMessage() const { return m_statusMessage; }
  const ScenarioDef& scenario() const { return m_scenario; }

  /// Number of kites and this step's measurements of kite i.
  std::size_t kiteCount() const { return m_kiteSamples.size(); }
  const KiteSample& kiteSample(std::size_t i) const { return m_kiteSamples[i]; }
  /// The kite's content name (or "inline").
  const std::string& kiteName(std::size_t i) const { return m_kiteNames[i]; }
  /// Mean wind direction (horizontal unit vector, world).
  Vec3 meanWindDirection() const { return m_meanWindDir; }

  /// Hash of the full simulation state.
  std::uint64_t stateHash() const;

 private:
  explicit World(ScenarioDef scenario);

  ScenarioDef m_scenario;
  Rng m_rng;
  double m_timeS = 0.0;
  std::uint64_t m_steps = 0;
  RunStatus m_status = RunStatus::Ok;
  std::string m_statusMessage;
  Vec3 m_meanWindDir = Vec3::UnitX();
  std::vector<KiteSample> m_kiteSamples;
  std::vector<std::string> m_kiteNames;
};

}  // namespace tako::sim
