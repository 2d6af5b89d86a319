#pragma once
// game/FreeFlight: the world of a free flight — the chosen kites, environment and
// wind — built as a scenario and resolved by assets, with the fallbacks the game
// takes when a name is unknown (the error is reported, the game goes on).

#include "GameOptions.h"

#include "tako/sim/World.h"

#include <string>
#include <vector>

namespace tako::game {

/// The world to fly, and what had to be replaced to get it.
struct FreeFlightWorld {
  sim::WorldDef def;
  std::vector<std::string> warnings;  ///< one line per fallback taken ("unknown kite 'x': flying rectangle")
};

/// The scenario of a free flight: one slot per kite, flyers 15 m apart across the
/// wind, each launched by a helper's toss at 40° elevation, 5° off the wind, and then
/// held (the player's device takes over the first kite's hand).
sim::ScenarioDef freeFlightScenario(const GameOptions& options);

/// Resolves the free flight (or options.scenario). An unknown kite becomes
/// "rectangle", an unknown environment "flat-field", each with a warning; the error
/// is returned only when even the fallbacks cannot be loaded.
Result<FreeFlightWorld> buildWorld(const GameOptions& options);

}  // namespace tako::game
