#include "tako/sim/World.h"

#include <cmath>

namespace tako::sim {

const char* runStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::Ok: return "ok";
    case RunStatus::NaN: return "nan";
    case RunStatus::Diverged: return "diverged";
  }
  return "?";
}

World::World(ScenarioDef scenario) : m_scenario(std::move(scenario)), m_rng(m_scenario.seed) {
  if (m_scenario.wind.directionDeg) {
    const double a = degToRad(*m_scenario.wind.directionDeg);
    m_meanWindDir = Vec3(std::cos(a), 0.0, std::sin(a));
  }
}

World::~World() = default;

Result<std::unique_ptr<World>> World::create(const ScenarioDef& scenario) {
  if (!scenario.kites.empty()) {
    return makeError(scenario.sourceFile, "kites",
                     "this build has no flight simulation yet (it lands with the flight issue); "
                     "expected a scenario without kites");
  }
  return std::unique_ptr<World>(new World(scenario));
}

RunStatus World::step() {
  if (m_status != RunStatus::Ok) return m_status;
  ++m_steps;
  // Time is steps × dt, not a running sum, so it never drifts over long runs.
  m_timeS = static_cast<double>(m_steps) * m_scenario.dtS;
  if (!std::isfinite(m_timeS)) {
    m_status = RunStatus::NaN;
    m_statusMessage = "simulation time is not finite";
  }
  return m_status;
}

std::uint64_t World::stateHash() const {
  StateHash h;
  h.add(m_steps);
  h.add(m_timeS);
  for (std::uint64_t word : m_rng.state()) h.add(word);
  for (const KiteSample& s : m_kiteSamples) {
    h.add(s.kitePositionM);
    h.add(s.handPositionM);
    h.add(s.tensionAtHandN);
  }
  return h.value();
}

}  // namespace tako::sim
