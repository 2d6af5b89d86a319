#include "FreeFlight.h"

#include "tako/assets/EnvironmentLoader.h"
#include "tako/assets/ScenarioLoader.h"

namespace tako::game {

sim::ScenarioDef freeFlightScenario(const GameOptions& options) {
  sim::ScenarioDef s;
  s.name = "free-flight";
  s.description = "Free flight from the game";
  // Free flight has no end: a long duration the player never reaches.
  s.durationS = 1.0e7;
  s.seed = 1;
  s.sourceFile = "<command line>";
  s.environment.name = options.environment;
  s.environment.sourceFile = "<command line>";
  s.environment.fieldPath = "--environment";
  s.wind.speedMps = options.windSpeedMps;
  s.wind.directionDeg = options.windDirectionDeg;
  s.wind.gustAmplitude = options.gustAmplitude;
  const auto count = options.kites.size();
  for (std::size_t i = 0; i < count; ++i) {
    sim::KiteSlotDef slot;
    slot.kite.name = options.kites[i];
    slot.kite.sourceFile = "<command line>";
    slot.kite.fieldPath = "--kite[" + std::to_string(i) + "]";
    slot.lineLengthM = options.lineLengthM;
    // Flyers stand 15 m apart across the wind so their lines never meet, centred on the first.
    const double z = 15.0 * static_cast<double>(i);
    slot.handM = Vec3(0.0, 1.5, z);
    slot.launch.elevationDeg = 40.0;
    slot.launch.azimuthDeg = 5.0;
    slot.launch.angleOfAttackDeg = 25.0;
    s.kites.push_back(slot);
  }
  return s;
}

Result<FreeFlightWorld> buildWorld(const GameOptions& options) {
  FreeFlightWorld out;
  if (!options.scenario.empty()) {
    auto def = assets::loadWorldDef(options.scenario);
    if (!def) return def.error();
    out.def = std::move(*def);
    return out;
  }
  GameOptions chosen = options;
  if (chosen.kites.empty()) chosen.kites.push_back("rectangle");
  // Check each name on its own first, so one bad name costs only itself.
  for (auto& name : chosen.kites) {
    auto kite = assets::loadKite(name);
    if (!kite) {
      out.warnings.push_back("kite '" + name + "': " + kite.error().describe() + " — flying 'rectangle' instead");
      name = "rectangle";
    }
  }
  if (auto env = assets::loadEnvironment(chosen.environment); !env) {
    out.warnings.push_back("environment '" + chosen.environment + "': " + env.error().describe() + " — using 'flat-field' instead");
    chosen.environment = "flat-field";
  }
  auto def = assets::resolveScenario(freeFlightScenario(chosen));
  if (!def) return def.error();
  out.def = std::move(*def);
  return out;
}

}  // namespace tako::game
