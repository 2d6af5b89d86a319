#pragma once
/// assets/ScenarioLoader: turns a scenario into a sim::WorldDef by resolving every
/// name it uses — the environment (content/environments/NAME.json), each kite
/// (content/kites/NAME.json or content/kites/NAME/kite.json), the coefficient tables
/// (content/aero/) — or reading the inline definitions, and applying the scenario's
/// wind overrides. Every error names the file and the field it came from.

#include "tako/aero/KiteDef.h"
#include "tako/core/Result.h"
#include "tako/sim/Scenario.h"
#include "tako/sim/World.h"

#include <filesystem>
#include <string>

namespace tako::assets {

/// Reads content/kites/NAME.json (or content/kites/NAME/kite.json for imported kites).
Result<aero::KiteDef> loadKite(const std::string& name);
/// The file a kite name refers to (whether or not it exists).
std::filesystem::path kitePath(const std::string& name);

/// Resolves a parsed scenario.
Result<sim::WorldDef> resolveScenario(const sim::ScenarioDef& scenario);
/// Reads and resolves a scenario file.
Result<sim::WorldDef> loadWorldDef(const std::filesystem::path& scenarioFile);

}  // namespace tako::assets
