#include "tako/assets/ScenarioLoader.h"

#include "tako/assets/EnvironmentLoader.h"
#include "tako/aero/Coefficients.h"
#include "tako/core/Json.h"
#include "tako/core/Paths.h"

namespace tako::assets {
namespace {

// An error from a file a scenario refers to, re-anchored at the scenario's field so
// the user sees both where the reference is and what is wrong in the referred file.
Error referredError(const sim::ContentRef& ref, const Error& inner) {
  return makeError(ref.sourceFile, ref.fieldPath, "\"" + ref.name + "\" cannot be used: " + inner.describe());
}

Result<Environment> resolveEnvironment(const sim::ContentRef& ref) {
  if (!ref.isInline()) {
    const auto path = paths::contentPath("environments/" + ref.name + ".json");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      return makeError(ref.sourceFile, ref.fieldPath,
                       "no environment named \"" + ref.name + "\" (expected the file " + path.string() + ")");
    auto env = loadEnvironmentFile(path);
    if (!env.ok()) return referredError(ref, env.error());
    return env;
  }
  json::Reader reader(ref.inlineObject, ref.sourceFile, ref.fieldPath);
  Environment env;
  if (auto o = reader.root()) env.def = fluid::parseEnvironmentDef(*o);
  TAKO_TRY(reader.finish());
  if (env.def.terrain.kind == fluid::TerrainKind::Heightmap)
    return makeError(ref.sourceFile, ref.fieldPath + ".terrain.type",
                     "an inline environment cannot use a heightmap image; expected \"flat\" or \"shapes\", or name an "
                     "environment file");
  env.terrain = fluid::buildAnalyticTerrain(env.def);
  return env;
}

Result<aero::KiteDef> resolveKite(const sim::ContentRef& ref) {
  if (!ref.isInline()) {
    const auto path = kitePath(ref.name);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      return makeError(ref.sourceFile, ref.fieldPath,
                       "no kite named \"" + ref.name + "\" (expected the file " + path.string() + ")");
    auto kite = aero::loadKiteFile(path);
    if (!kite.ok()) return referredError(ref, kite.error());
    return kite;
  }
  json::Reader reader(ref.inlineObject, ref.sourceFile, ref.fieldPath);
  aero::KiteDef def;
  if (auto o = reader.root()) aero::parseKiteDef(*o, def);
  TAKO_TRY(reader.finish());
  return def;
}

}  // namespace

std::filesystem::path kitePath(const std::string& name) {
  const auto folder = paths::contentPath("kites/" + name + "/kite.json");
  std::error_code ec;
  if (std::filesystem::exists(folder, ec)) return folder;
  return paths::contentPath("kites/" + name + ".json");
}

Result<aero::KiteDef> loadKite(const std::string& name) { return aero::loadKiteFile(kitePath(name)); }

Result<sim::WorldDef> resolveScenario(const sim::ScenarioDef& scenario) {
  sim::WorldDef def;
  def.scenario = scenario;
  auto env = resolveEnvironment(scenario.environment);
  if (!env.ok()) return env.error();
  def.environment = std::move(env->def);
  def.terrain = std::move(env->terrain);

  // The scenario's wind overrides the environment's.
  fluid::WindDef& wind = def.environment.wind;
  if (scenario.wind.speedMps) wind.speedMps = *scenario.wind.speedMps;
  if (scenario.wind.directionDeg) wind.directionDeg = *scenario.wind.directionDeg;
  if (scenario.wind.gustAmplitude) {
    wind.gust.amplitudeFraction = *scenario.wind.gustAmplitude;
    // "No gusts" means a steady wind: the turbulence goes with them.
    if (*scenario.wind.gustAmplitude == 0.0) wind.turbulence.intensity = 0.0;
  }
  if (scenario.wind.gustTimeScaleS) wind.gust.timeScaleS = *scenario.wind.gustTimeScaleS;

  for (const sim::KiteSlotDef& slot : scenario.kites) {
    auto kite = resolveKite(slot.kite);
    if (!kite.ok()) return kite.error();
    def.kites.push_back(std::move(*kite));
    def.kiteNames.push_back(slot.kite.isInline() ? "inline" : slot.kite.name);
  }
  auto tables = aero::loadCoefficientTables();
  if (!tables.ok()) return tables.error();
  def.tables = std::move(*tables);
  return def;
}

Result<sim::WorldDef> loadWorldDef(const std::filesystem::path& scenarioFile) {
  auto scenario = sim::loadScenarioFile(scenarioFile);
  if (!scenario.ok()) return scenario.error();
  return resolveScenario(*scenario);
}

}  // namespace tako::assets
